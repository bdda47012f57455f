# Unit, physics, paper and CLI tests (cmocka).  SRCDIR and SHOCKOPT reach the
# tests through the environment, so they run from any directory.
test_env = environment()
test_env.set('SHOCKOPT_SRCDIR', meson.project_source_root())
test_env.set('SHOCKOPT_BIN', shockopt.full_path())

if cmocka_dep.found()
  unit_tests = {
    'base' : ['unit/test_base.c'],
    'numfmt' : ['unit/test_numfmt.c'],
    'physics' : ['unit/test_physics.c'],
    'stack' : ['unit/test_stack.c'],
    'case_stack' : ['unit/test_case_stack.c'],
    'objectives' : ['unit/test_objectives.c'],
    'case_io' : ['unit/test_case_io.c'],
    'paper' : ['unit/test_paper.c'],
    'fit' : ['unit/test_fit.c'],
    'cli' : ['unit/test_cli.c'],
    'cli2' : ['unit/test_cli2.c'],
    # a review's defects: verdicts without the rig, --designs values, runs show, ...
    'cli3' : ['unit/test_cli3.c'],
    'vibration' : ['unit/test_vibration.c'],
    'psd_stats' : ['unit/test_psd_stats.c'],
    'simulate' : ['unit/test_simulate.c'],
    'sim_outputs' : ['unit/test_sim_outputs.c'],
    'evaluate' : ['unit/test_evaluate.c'],
    'opt' : ['unit/test_opt.c'],
    'hypervolume' : ['unit/test_hypervolume.c'],
    'damper_opt' : ['unit/test_damper_opt.c'],
    'plot' : ['unit/test_plot.c'],
    'cli_plot' : ['unit/test_cli_plot.c'],
    'cli_picture' : ['unit/test_cli_picture.c'],
    'robust' : ['unit/test_robust.c'],
    'robust_opt' : ['unit/test_robust_opt.c'],
    'refine' : ['unit/test_refine.c'],
    'records' : ['unit/test_records.c'],
    'race' : ['unit/test_race.c'],
    'cli_race' : ['unit/test_cli_race.c'],
    'resume' : ['unit/test_resume.c'],
    'thermo' : ['unit/test_thermo.c'],
    'cli_options' : ['unit/test_cli_options.c'],
    'numerics' : ['unit/test_numerics.c'],
    'cli_threads' : ['unit/test_cli_threads.c'],
    'run' : ['unit/test_run.c'],
    # issue 24's input defects: wrapped integers, @include, messages, rig rules
    'case_input' : ['unit/test_case_input.c'],
    'mount' : ['unit/test_mount.c'],
    'cli_compare' : ['unit/test_cli_compare.c'],
    'runs' : ['unit/test_runs.c'],
    'doubt' : ['unit/test_doubt.c'],
    'text_wrap' : ['unit/test_text_wrap.c'],
    # issue 21 item 5: the valves' lifts as second-order elements
    'valve_dyn' : ['unit/test_valve_dyn.c'],
  }
  foreach name, srcs : unit_tests
    exe = executable('test_' + name, srcs,
      include_directories : include_directories('.'),
      dependencies : [study_dep, plot_dep, cmocka_dep, thread_dep])
    test(name, exe, env : test_env, depends : shockopt, timeout : 300)
  endforeach
  # opt/pool with pthread_create wrapped at link time (test_pool.c fails the
  # Nth call): a worker that cannot start is an error, not a smaller pool
  test_pool = executable('test_pool', 'unit/test_pool.c',
    include_directories : include_directories('.'),
    link_args : ['-Wl,--wrap=pthread_create'],
    dependencies : [study_dep, cmocka_dep, thread_dep, m_dep])
  test('pool', test_pool, env : test_env, timeout : 300)
  # ui/picture alone: UTF-8 for cairo, a failed drawing not written
  test('picture', executable('test_picture', 'unit/test_picture.c',
      include_directories : include_directories('.'),
      dependencies : [picture_dep, cmocka_dep]),
    env : test_env)
  # ui/screen: the table of screens and the key tables (links the ncurses ui/)
  test('screens', executable('test_screens', 'unit/test_screens.c',
      include_directories : include_directories('.'),
      dependencies : [ui_dep, cmocka_dep, thread_dep]),
    env : test_env)
else
  error('cmocka not found: run share/bootstrap.sh (installs libcmocka-dev)')
endif

# Allocation failures in opt/ and study/ (issue 19 item 6; tests/fault): the
# unit tests with the program's allocations wrapped at link time
# (fault_wrap.c), so each error path runs; both builds (ASan checks that a
# failed call leaks nothing).
test_alloc_faults = executable('test_alloc_faults', 'unit/test_alloc_faults.c',
  'fault/fault_wrap.c', 'fault/fault.c',
  include_directories : include_directories('.'),
  link_args : ['-Wl,--wrap=malloc', '-Wl,--wrap=calloc', '-Wl,--wrap=realloc',
    '-Wl,--wrap=strdup'],
  dependencies : [study_dep, cmocka_dep, thread_dep])
test('alloc_faults', test_alloc_faults, env : test_env, timeout : 300)

# End-to-end TUI tests in a private tmux server (TAP on stdout).  Each has its
# own server (-L), work directory and runs directory: they run beside each
# other and the rest (serial, they had left a core idle for ~2 of the CI's
# 13 minutes); their waits poll the screen with timeouts of 10 s and more.
bash = find_program('bash')
test('tui', bash,
  args : [files('tui/tui_test.sh'), shockopt.full_path(), meson.project_source_root()],
  depends : shockopt, timeout : 600)
test('tui2', bash,
  args : [files('tui/tui2_test.sh'), shockopt.full_path(), meson.project_source_root()],
  depends : shockopt, timeout : 600)
# The TUI's curves.csv export against `shockopt curves` of the same design
# (issue 19 item 5: the same bytes below the '#' lines).
test('tui_export', bash,
  args : [files('tui/export_test.sh'), shockopt.full_path()],
  depends : shockopt, timeout : 120)
# I: the plot shown as a picture (PNG, SVG: size, bytes, title and axis
# labels), the default name, the overwrite question, the refusals (~4 s).
test('tui_picture', bash,
  args : [files('tui/picture_test.sh'), shockopt.full_path()],
  depends : shockopt, timeout : 120)
# The screen interface (issue 19): frames per key from the program's trace,
# the Plots screen's plot kept between frames, key-bar entries, mouse cells.
test('tui_screens', bash,
  args : [files('tui/screens_test.sh'), shockopt.full_path(), meson.project_source_root()],
  depends : shockopt, timeout : 600)
# Issue 23 at 80x24: prompts with the value selected (typing replaces it),
# band edits that keep the nominal, the reference picker, overlays.
test('tui_compare', bash,
  args : [files('tui/compare_test.sh'), shockopt.full_path(), meson.project_source_root()],
  depends : shockopt, timeout : 300)
# Runs that outlive the TUI (issue 20): SIGHUP mid-run, the Runs screen's
# stop / resume / load / stale, tui --run, the header's bytes (10 s here;
# HEADER_S=60 bash tests/tui/runs_test.sh BUILD/shockopt . on demand).
test('tui_runs', bash,
  args : [files('tui/runs_test.sh'), shockopt.full_path(), meson.project_source_root()],
  depends : shockopt, timeout : 600)
# The Pareto screen's doubt column (issue 21 item 6): v reads a doubt CSV.
test('tui_doubt', bash,
  args : [files('tui/doubt_test.sh'), shockopt.full_path(), meson.project_source_root()],
  depends : shockopt, timeout : 300)
# The Stacks screen (issue 21 item 1): a tapered stack listed with its
# stresses, edited, refused where the design or the loader says so, saved.
test('tui_stacks', bash,
  args : [files('tui/stacks_test.sh'), shockopt.full_path()],
  depends : shockopt, timeout : 120)
# Issue 23 item 1 at 80x24 and 200x50: designs pinned from Pareto on the
# force, PSD, stress and s-N plots (legend names, glyphs), the reference's
# spectrum, C changing the reference, d on PSD, b's zoom, Pareto's marks.
test('tui_overlay', bash,
  args : [files('tui/overlay_test.sh'), shockopt.full_path(), meson.project_source_root()],
  depends : shockopt, timeout : 300)
# Issue 23 at 80x24 and 200x50 (items 2 and 5): prompts, band edits, the
# stress plot, text wrapped whole (m log, Help, status, prompt labels),
# Design's eps_PSD record and r's long record, the wide layouts (16 s here).
test('tui_wide', bash,
  args : [files('tui/wide_test.sh'), shockopt.full_path(), meson.project_source_root()],
  depends : shockopt, timeout : 300)
# A seeded monkey test (3000 keys, 40 resizes, a run going; ~60 s); the long
# run is on demand: tests/tui/monkey.sh BUILD/shockopt --keys 50000.
test('tui_monkey', bash,
  args : [files('tui/monkey.sh'), shockopt.full_path()],
  depends : shockopt, timeout : 240)

# optimize and enumerate across MPI ranks (issue 11; TAP; "ok # SKIP" without
# mpirun): byte-identical files for any ranks and threads, failures, resume.
# batch_probe: the hand-out of a screened batch on its own (opt/ only).
mpi_probe_args = []
mpi_probe_deps = [shockopt]
if mpi_dep.found()
  batch_probe = executable('batch_probe', 'mpi/batch_probe.c', dependencies : opt_dep)
  mpi_probe_args = [batch_probe.full_path()]
  mpi_probe_deps += batch_probe
endif
test('mpi', bash,
  args : [files('mpi/mpi_test.sh'), shockopt.full_path(), meson.project_source_root(),
    mpi_dep.found() ? '1' : '0'] + mpi_probe_args,
  # mostly waiting (about 8 s CPU in release): beside the fuzz smoke
  depends : mpi_probe_deps, timeout : 300, priority : 90)

# The progress lines of optimize and enumerate (issue 13; TAP): terminal
# width, one line per generation / percent in a pipe, rate and ETA.
test('progress', bash, args : [files('progress/progress_test.sh'), shockopt.full_path()],
  depends : shockopt, timeout : 120)

# Shell completion (issue 23 item 6; TAP): `shockopt __complete` against the
# commands' --help, the case default's keys (a sample set with --set), the
# designs of -c FILE, and the bash script's COMPREPLY.  ~3 s.
test('completion', find_program('python3'),
  args : [files('completion_test.py'), shockopt.full_path(), meson.project_source_root()],
  depends : shockopt, timeout : 120)

# Measured data with units (issue 23 item 3; TAP): headers and --units in
# m/s, mm/s, in/s; N, kN, kgf, lbf against the model's own curve (fit >= 99 %),
# a text column, the range and unit-mistake refusals.  ~3 s.
test('units', find_program('python3'),
  args : [files('units_test.py'), shockopt.full_path()], depends : shockopt, timeout : 120)

# The layers' include directions (README "Layout"), and a proof that the
# check catches a wrong-way include.
sh = find_program('sh')
test('layers', sh, args : [files('check_layers.sh'), meson.project_source_root()])
# The release tree links the optimized SUNDIALS bootstrap built (issue 22
# item 3; share/sundials_build.sh says why); a tree without it (the ASan tree)
# the system's shared library.  No skip: summarize.py counts a skip as failed.
test('sundials_opt', sh,
  args : [files('check_sundials_opt.sh'), meson.project_source_root(),
    meson.project_build_root(), get_option('buildtype')] + get_option('cmake_prefix_path'),
  depends : shockopt)
# --version names the commit built (the MPI ranks' signature tells builds apart by it)
test('build_id', sh, args : [files('check_build_id.sh'), meson.project_source_root(),
    shockopt.full_path()], depends : shockopt)
# `meson install --destdir` installs the binary, man page and share/doc/model.md
test('install', sh, args : [files('check_install.sh'), meson.project_build_root()],
  depends : shockopt, is_parallel : false,
  priority : -100)  # alone, so last: a serial test makes the running ones drain first
test('layers_selftest', sh,
  args : [files('check_layers_selftest.sh'), meson.project_source_root()],
  timeout : 120)  # two passes of the shell check: ~15 s idle, 31 s seen on a loaded machine

# Out of memory in a whole command (issue 19 item 6, issue 24 extends it):
# tests/fault/fault_shim.c, an LD_PRELOAD library built for the tests only,
# fails the N-th allocation; fault_sweep.py runs `optimize` for N over its
# allocations (TAP): exit 1/2 naming what failed or the fault-free files,
# no signal death outside a dependency, and every fault in the damper
# problem's set-up exit 1 with "damper problem set-up".  The suite's share:
# every 8th point and all of the set-up's; the whole sweep on demand:
#   tests/fault/fault_sweep.py --all --bin build/shockopt \
#     --shim build/tests/libfault_shim.so --work /tmp/sweep -- optimize \
#     --pop 8 --gens 2 --no-psd --threads 1 -o {out}
# Release build only: ASan owns malloc.
if get_option('b_sanitize') == 'none'
  fault_shim = shared_library('fault_shim', 'fault/fault_shim.c', 'fault/fault.c',
    build_by_default : false, install : false)
  python3 = find_program('python3')
  sweep_base = [files('fault/fault_sweep.py'), '--bin', shockopt.full_path(),
    '--shim', fault_shim.full_path()]
  sweep = sweep_base + ['--focus', 'damper_problem_setup=damper problem set-up']
  test('fault_optimize', python3,
    args : sweep + ['--work', meson.current_build_dir() / 'fault-optimize', '--stride', '8',
      '--', 'optimize', '--pop', '8', '--gens', '2', '--no-psd', '--threads', '1', '-o', '{out}'],
    depends : [shockopt, fault_shim], timeout : 600)
  # every rename of a 5-generation optimize (33 points, ~4 s): a failed file
  # leaves progress.cfg failed, its stop not "running" and its checkpoint
  # generation the checkpoint in place (found by review)
  test('fault_optimize_rename', python3,
    args : sweep_base + ['--work', meson.current_build_dir() / 'fault-optimize-rename', '--all',
      '--kind', 'rename', '--', 'optimize', '--pop', '8', '--gens', '5', '--no-psd', '--seed', '3',
      '--threads', '1', '-o', '{out}'],
    depends : [shockopt, fault_shim], timeout : 120)
  # kill -9 at every rename of it (33 points, ~8 s): what each leaves resumes
  # (or, before the first checkpoint, starts again with --force) to the
  # fault-free files, and progress.cfg names the checkpoint in place (found
  # by review: it named the one before while the result files were written)
  test('fault_optimize_kill', python3,
    args : sweep_base + ['--work', meson.current_build_dir() / 'fault-optimize-kill', '--all',
      '--kind', 'rename', '--kill', '--rerun', 'optimize --resume {out} --threads 1',
      '--rerun', 'optimize --pop 8 --gens 5 --no-psd --seed 3 --threads 1 -o {out} --force',
      '--', 'optimize', '--pop', '8', '--gens', '5', '--no-psd', '--seed', '3',
      '--threads', '1', '-o', '{out}'],
    depends : [shockopt, fault_shim], timeout : 180)
  # the set-up with all it can allocate: yield cache and vibration records too
  test('fault_setup', python3,
    args : sweep + ['--work', meson.current_build_dir() / 'fault-setup', '--stride', '0',
      '--', 'optimize', '--pop', '4', '--gens', '0', '--threads', '1',
      '--set', 'optimizer.seed_weighted_sum=false', '--set', 'excitation.long_record_s=3',
      '--set', 'optimizer.min_yield=0.1', '--set', 'optimizer.yield_samples=8', '-o', '{out}'],
    depends : [shockopt, fault_shim], timeout : 300)
  # `case save` and `eval --no-psd --csv` of the paper case (issue 24): every
  # allocation outside the case's parse and every 16th inside it (about 800
  # each, most of them libconfig's own: their signal deaths are listed with
  # the frame); no fault may exit 0 with a file that differs.  The whole
  # sweep on demand (802 and 806 points, about 40 s each on 2 cores):
  #   tests/fault/fault_sweep.py --all --mkdir --bin build/shockopt \
  #     --shim build/tests/libfault_shim.so --work /tmp/sweep -- \
  #     case save share/cases/paper.cfg {out}/case.cfg
  #   (the same with -- eval --no-psd --csv -o {out}/eval.csv)
  paper_cfg = meson.project_source_root() / 'share' / 'cases' / 'paper.cfg'
  test('fault_case_save', python3,
    args : sweep_base + ['--work', meson.current_build_dir() / 'fault-case-save', '--mkdir',
      '--stride', '16', '--outside', 'cli_load_case_set',
      '--', 'case', 'save', paper_cfg, '{out}/case.cfg'],
    depends : [shockopt, fault_shim], timeout : 300)
  test('fault_eval', python3,
    args : sweep_base + ['--work', meson.current_build_dir() / 'fault-eval', '--mkdir',
      '--stride', '16', '--outside', 'cli_load_case_set',
      '--', 'eval', '--no-psd', '--csv', '-o', '{out}/eval.csv'],
    depends : [shockopt, fault_shim], timeout : 300)
  # every allocation of the CSV reader under eval --designs (22 points, 4 s):
  # getline's failed growth was the end of the file ("no design columns")
  test('fault_csv', python3,
    args : sweep_base + ['--work', meson.current_build_dir() / 'fault-csv', '--mkdir',
      '--stride', '0', '--cover', 'csv_table_read', '--', 'eval', '--no-psd', '--designs',
      meson.project_source_root() / 'tests' / 'data' / 'paper_tables' / 'table7_designs.csv',
      '--threads', '1', '-o', '{out}/batch.csv'],
    depends : [shockopt, fault_shim], timeout : 120)
else
  # The ASan tree: the shim itself unsanitized, preloaded after ASan's
  # runtime (which must come first); its write, fsync, rename and thread
  # interposers stay in front of ASan's interceptors (malloc is ASan's).
  fault_shim = shared_library('fault_shim', 'fault/fault_shim.c', 'fault/fault.c',
    c_args : ['-fno-sanitize=all'], link_args : ['-fno-sanitize=all'],
    build_by_default : false, install : false)
  python3 = find_program('python3')
  asan_rt = run_command(meson.get_compiler('c').cmd_array() + ['-print-file-name=libasan.so'],
    check : true).stdout().strip()
endif
# Issue 24 items 1 and 3: write, fsync, rename and pthread_create failures
# (tests/fault/fault_commands.py) in case save, eval --designs, optimize
# with its checkpoint, enumerate of 4 designs, robust and sweep: every 4th
# fault point and the last of each command and kind (exit 1/2 naming the
# failure, no sanitizer report, the replaced -o file whole, the case intact,
# progress.cfg "failed", a rerun without faults giving the fault-free files;
# about 35 s release, 70 s ASan).  Every point on demand:
#   tests/fault/fault_commands.py --all --bin build/shockopt \
#     --shim build/tests/libfault_shim.so --work /tmp/fault-commands
fault_io_args = [files('fault/fault_commands.py'), '--bin', shockopt.full_path(),
  '--shim', fault_shim.full_path(), '--work', meson.current_build_dir() / 'fault-io',
  '--stride', '4']
if get_option('b_sanitize') != 'none'
  fault_io_args += ['--preload', asan_rt]
endif
test('fault_io', python3, args : fault_io_args, depends : [shockopt, fault_shim], timeout : 300)
# A thread that cannot start in a TUI-started run (issue 24 item 2): the
# follower's, then the run's pool: the reason shown, progress.cfg failed,
# no front saved.  Release only (the TUI under ASan with a preload is not
# what it tests).
if get_option('b_sanitize') == 'none'
  test('tui_fault_start', bash,
    args : [files('tui/fault_start_test.sh'), shockopt.full_path(), meson.project_source_root(),
      fault_shim.full_path()],
    depends : [shockopt, fault_shim], timeout : 120)
endif

# Fuzz smoke (tests/fuzz/): clang-14 libFuzzer targets built from the sources
# by tests/fuzz/build.sh (~25 s), each of the seven run 5 s on its committed
# corpus after replaying it (~60 s in all); skipped (77) without clang-14's
# libFuzzer.  Long runs: tests/fuzz/run.sh --runs 1000000 (issue 24: a
# million executions per target) or --seconds 600.
# Only in the plain build: the targets carry their own ASan/UBSan.
if get_option('b_sanitize') == 'none'
  test('fuzz', sh,
    args : [files('fuzz/run.sh'), '--seconds', '5', '--out', meson.current_build_dir() / 'fuzz'],
    # one core for ~60 s: started first, beside the MPI test
    timeout : 900, priority : 100)
endif
