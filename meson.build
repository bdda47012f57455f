project('shockopt', 'c',
  version : '0.1.0',
  license : 'MIT',
  meson_version : '>= 0.63',
  default_options : ['c_std=c17', 'warning_level=3', 'buildtype=release'])

cc = meson.get_compiler('c')
add_project_arguments('-D_DEFAULT_SOURCE', '-DSHOCKOPT_VERSION="@0@"'.format(meson.project_version()),
  language : 'c')

m_dep = cc.find_library('m')
thread_dep = dependency('threads')
gsl_dep = dependency('gsl')
config_dep = dependency('libconfig')
fftw_dep = dependency('fftw3')
# the planner lock (fftw_make_planner_thread_safe) lives in libfftw3_threads
fftw_threads_dep = cc.find_library('fftw3_threads')
ncurses_dep = dependency('ncursesw')
# cairo: the pictures (PNG, SVG, PDF) of `shockopt plot --format` and `report`
cairo_dep = dependency('cairo')
# fontconfig (cairo's font source; libcairo2-dev brings it): FcFini, to free
# its caches when a command's pictures are done
fontconfig_dep = dependency('fontconfig')
cmocka_dep = dependency('cmocka', required : false)
# MPI (meson_options.txt): opt/mpi_pool.c, mpi_batch.c and mpi_serve.c with it,
# opt/mpi_none.c (one rank, multi-rank launches refused) without; only opt/
# sees mpi.h.
mpi_dep = dependency('mpi', language : 'c', required : get_option('mpi'))
mpi_src = mpi_dep.found() ? ['opt/mpi_pool.c', 'opt/mpi_batch.c', 'opt/mpi_serve.c',
  'opt/mpi_fault.c'] : ['opt/mpi_none.c']
# SUNDIALS 6.x and 7.x (7.0 changed the error handling and SUNContext_Create):
# the major version found selects the API in model/cvode_compat.h.  Another
# SUNDIALS: -Dcmake_prefix_path=PREFIX (tests/check_sundials7.sh builds 7.x).
# Its headers are system headers: their warnings are not ours (7.0.0's
# nvector_serial.h has an unused parameter).
sundials_dep = dependency('SUNDIALS', method : 'cmake',
  modules : ['SUNDIALS::cvode', 'SUNDIALS::nvecserial'], version : ['>= 6.0', '< 8'],
  include_type : 'system')
sundials_args = ['-DSHOCKOPT_SUNDIALS_MAJOR=' + sundials_dep.version().split('.')[0]]

# Layers (README "Layout"): src -> ui -> study -> model, opt -> base.  Each
# library sees only its own and its lower layers' headers, so an include that
# points up or sideways does not compile (tests/check_layers.sh checks too).
base_inc = include_directories('base')
model_inc = include_directories('model', 'base')
opt_inc = include_directories('opt', 'base')
study_inc = include_directories('study', 'model', 'opt', 'base')
plot_inc = include_directories('ui')
ui_inc = include_directories('ui', 'study', 'model', 'opt', 'base')
src_inc = include_directories('src', 'ui', 'study', 'model', 'opt', 'base')

# base/: what every layer uses: errors, atomic files, units, the CSV reader,
# the number formatter (its table of powers of ten made and checked at build
# time by base/numfmt_pow10.py: exact integer arithmetic, Python's)
numfmt_pow10_c = custom_target('numfmt_pow10',
  input : 'base/numfmt_pow10.py',
  output : 'numfmt_pow10.c',
  command : [import('python').find_installation(), '@INPUT@', '@OUTPUT@'])
base_lib = static_library('shockbase',
  'base/err.c', 'base/atomic_file.c', 'base/csv.c', 'base/unit_names.c', 'base/infile.c', 'base/numfmt.c',
  'base/utf8.c',
  numfmt_pow10_c,
  include_directories : base_inc, implicit_include_directories : false,
  dependencies : [m_dep])
base_dep = declare_dependency(link_with : base_lib, include_directories : base_inc,
  dependencies : [m_dep])

# model/: physics only: no libconfig, no opt/, no ncurses, no globals (SI inside)
model_lib = static_library('shockmodel',
  'model/case.c', 'model/fluid.c', 'model/orifice.c',
  'model/valve_stack.c', 'model/valve_net.c', 'model/valve_dyn.c', 'model/damper.c',
  'model/roark.c', 'model/stack_law.c', 'model/band_chol.c',
  'model/fatigue.c', 'model/objectives.c', 'model/evaluate.c', 'model/fit.c',
  'model/excitation.c', 'model/spectrum.c', 'model/rig.c', 'model/simulate.c',
  'model/sim_model.c', 'model/cvode_kernels.c',
  'model/vibration.c',
  'model/cvode_compat.c', 'model/root.c', 'model/fv_curve.c',
  c_args : sundials_args,
  include_directories : model_inc, implicit_include_directories : false,
  dependencies : [base_dep, gsl_dep, m_dep, sundials_dep, fftw_dep, fftw_threads_dep, thread_dep])
model_dep = declare_dependency(link_with : model_lib, include_directories : model_inc,
  compile_args : sundials_args,
  dependencies : [base_dep, gsl_dep, m_dep, sundials_dep, fftw_dep, fftw_threads_dep, thread_dep])

# opt/: the optimizer, knows nothing of dampers (problems come as callbacks);
# only its checkpoint file uses libconfig, only the race's margin GSL (its t quantile)
opt_lib = static_library('shockopt_opt',
  'opt/problem.c', 'opt/pareto.c', 'opt/pareto_hv.c', 'opt/pool.c', 'opt/memo.c', 'opt/nsga2.c',
  'opt/nsga2_vary.c', 'opt/nsga2_progress.c',
  'opt/enumerate.c', 'opt/race.c', 'opt/rank.c', 'opt/seeding.c', 'opt/testprob.c', 'opt/archive.c',
  'opt/checkpoint.c', 'opt/checkpoint_text.c', 'opt/mpi_env.c', mpi_src,
  include_directories : opt_inc, implicit_include_directories : false,
  dependencies : [base_dep, m_dep, thread_dep, config_dep, mpi_dep, gsl_dep])
opt_dep = declare_dependency(link_with : opt_lib, include_directories : opt_inc,
  dependencies : [base_dep, m_dep, thread_dep, config_dep, mpi_dep, gsl_dep])

# The built-in case is share/cases/paper.cfg compiled in.
embed = executable('embed', 'src/embed.c', native : true)
default_case_c = custom_target('default_case',
  input : 'share/cases/paper.cfg',
  output : 'default_case.c',
  command : [embed, 'shockopt_default_case', '@INPUT@', '@OUTPUT@'])

# the source tree's commit, for the MPI ranks' signature (study/run.c): a
# rank running a build of another commit is refused (the version is the same)
build_id_h = vcs_tag(command : ['git', 'describe', '--always', '--dirty', '--abbrev=12'],
  input : 'study/build_id.h.in', output : 'build_id.h',
  fallback : meson.project_version())

# study/: the case as a design study: case files (libconfig), band rules, the
# damper as an opt/ problem, result files, ranking.  Used by ui/ and src/.
study_lib = static_library('shockstudy',
  'study/case_schema.c', 'study/case_load.c', 'study/case_text.c', 'study/case_tables.c',
  'study/case_check.c', 'study/cvp.c', 'study/dyno_loop.c', 'study/case_uncertainty.c',
  'study/case_valve_dynamics.c',
  'study/case_write.c', 'study/case_show.c',
  'study/case_field.c', 'study/case_fluid.c', 'study/bands.c', 'study/damper_problem.c', 'study/dp_results.c', 'study/dp_pair.c',
  'study/robust.c',
  'study/records.c', 'study/refine.c', 'study/refine_long.c', 'study/doubt.c', 'study/dp_race.c',
  'study/curves.c',
  'study/robust_sample.c', 'study/robust_yield.c', 'study/robust_sobol.c', 'study/robust_sens.c',
  'study/run.c', 'study/run_enum.c', 'study/run_dir.c', 'study/run_lock.c', 'study/run_progress.c', 'study/run_record.c', 'study/run_report.c', 'study/runs.c',
  'study/case_stack.c',
  default_case_c, build_id_h,
  include_directories : [study_inc, include_directories('.')], # build_id.h, made in the build root implicit_include_directories : false,
  dependencies : [config_dep, model_dep, opt_dep])
study_dep = declare_dependency(link_with : study_lib, include_directories : study_inc,
  dependencies : [config_dep, model_dep, opt_dep])

# ui/plot: the pure text-plot rasterizer and ui/plots, the program's plots
# built on it (no ncurses: the TUI blits them, `shockopt plot` prints them)
plot_lib = static_library('shockplot', 'ui/plot.c', 'ui/plots.c', 'ui/plots_more.c',
  'ui/plot_layout.c', 'ui/text_wrap.c',
  include_directories : ui_inc, implicit_include_directories : false,
  dependencies : [study_dep, m_dep])
plot_dep = declare_dependency(link_with : plot_lib, include_directories : plot_inc,
  dependencies : [study_dep])

# ui/picture: plots drawn with cairo (PNG, SVG, PDF) from the same recorded
# drawing calls; the only user of cairo
picture_lib = static_library('shockpicture', 'ui/picture.c', 'ui/picture_plot.c',
  include_directories : ui_inc, implicit_include_directories : false,
  dependencies : [cairo_dep, fontconfig_dep, plot_dep, base_dep, m_dep])
picture_dep = declare_dependency(link_with : picture_lib, include_directories : plot_inc,
  dependencies : [plot_dep])

# ui/: the ncurses front end (the only user of ncurses)
ui_lib = static_library('shockui', 'ui/tui.c', 'ui/app.c', 'ui/keymap.c', 'ui/jobs.c', 'ui/jobs_oneshot.c',
  'ui/screen_design.c', 'ui/screen_bands.c', 'ui/screen_model.c', 'ui/screen_opt.c',
  'ui/screen_pareto.c', 'ui/screen_plots.c', 'ui/screen_sens.c', 'ui/list_view.c', 'ui/cell_grid.c', 'ui/line_edit.c',
  'ui/screen.c', 'ui/screens.c', 'ui/screen_help.c', 'ui/screen_log.c', 'ui/files.c',
  'ui/compare.c', 'ui/pins.c',
  'ui/follow.c', 'ui/screen_runs.c', 'ui/screen_stacks.c',
  include_directories : ui_inc, implicit_include_directories : false,
  dependencies : [ncurses_dep, study_dep, plot_dep, picture_dep, thread_dep])
ui_dep = declare_dependency(link_with : ui_lib, include_directories : ui_inc,
  dependencies : [ncurses_dep, study_dep, plot_dep, picture_dep, thread_dep])

# src/: main and the CLI subcommands
shockopt = executable('shockopt',
  'src/main.c', 'src/cli_case.c', 'src/cli_eval.c', 'src/cli_fit.c', 'src/cli_vib.c',
  'src/cli_run.c', 'src/cli_optimize.c', 'src/cli_enumerate.c', 'src/cli_runs.c', 'src/cli_rank.c',
  'src/cli_robust.c', 'src/cli_doubt.c', 'src/cli_doubt_report.c', 'src/cli_util.c', 'src/cli_sweep.c', 'src/cli_compare.c', 'src/cli_curves.c', 'src/cli_eval_report.c',
  'src/cli_eval_batch.c',
  'src/cli_plot.c', 'src/cli_options.c', 'src/cli_parse.c',
  'src/cli_progress.c', 'src/cli_complete.c', 'src/cli_measured.c', 'src/cli_picture.c',
  'src/cli_report.c',
  'src/cli_report_html.c', 'src/cli_compare_loops.c', build_id_h,
  include_directories : [src_inc, include_directories('.')], # build_id.h: -V's build
  implicit_include_directories : false,
  dependencies : [ui_dep, picture_dep, study_dep, thread_dep],
  install : true)

subdir('tests')
subdir('bench')
# `meson install -C build` (README): the binary, the man page, and the model
# document with the fit notes in PREFIX/share/doc/shockopt
install_man('share/shockopt.1')
# bash completion: PREFIX/share/bash-completion/completions, where
# bash-completion looks (its XDG_DATA_DIRS lookup covers /usr/local too)
bash_completion_dir = get_option('datadir') / 'bash-completion' / 'completions'
install_data('share/completion/shockopt.bash', rename : 'shockopt', install_dir : bash_completion_dir)
install_data('share/doc/model.md', 'share/FIT.md',
  install_dir : get_option('datadir') / 'doc' / meson.project_name())
