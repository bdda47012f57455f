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
cmocka_dep = dependency('cmocka', required : false)
sundials_dep = dependency('SUNDIALS', method : 'cmake',
  modules : ['SUNDIALS::cvode', 'SUNDIALS::nvecserial'])

inc = include_directories('model', 'opt', 'src', 'ui')

# model/: physics, no I/O beyond stdio, no ncurses, no globals
model_lib = static_library('shockmodel',
  'model/err.c', 'model/case.c', 'model/fluid.c', 'model/orifice.c',
  'model/valve_stack.c', 'model/valve_net.c', 'model/damper.c',
  'model/fatigue.c', 'model/objectives.c', 'model/evaluate.c', 'model/fit.c',
  'model/excitation.c', 'model/spectrum.c', 'model/rig.c', 'model/simulate.c',
  'model/sim_model.c', 'model/cvode_kernels.c',
  'model/vibration.c',
  include_directories : inc,
  dependencies : [gsl_dep, m_dep, sundials_dep, fftw_dep, fftw_threads_dep, thread_dep])
model_dep = declare_dependency(link_with : model_lib, include_directories : inc,
  dependencies : [gsl_dep, m_dep, sundials_dep, fftw_dep, fftw_threads_dep, thread_dep])

# opt/: the optimizer, knows nothing of dampers (problems come as callbacks)
opt_lib = static_library('shockopt_opt',
  'opt/problem.c', 'opt/pareto.c', 'opt/pool.c', 'opt/memo.c', 'opt/nsga2.c',
  'opt/enumerate.c', 'opt/rank.c', 'opt/seeding.c', 'opt/testprob.c',
  include_directories : inc,
  dependencies : [m_dep, thread_dep, config_dep])
opt_dep = declare_dependency(link_with : opt_lib, include_directories : inc,
  dependencies : [m_dep, thread_dep, config_dep])

# ui/plot: the pure text-plot rasterizer (no ncurses; tested on golden text)
plot_lib = static_library('shockplot', 'ui/plot.c',
  include_directories : inc, dependencies : [m_dep])
plot_dep = declare_dependency(link_with : plot_lib, include_directories : inc)

# The built-in case is share/cases/paper.cfg compiled in.
embed = executable('embed', 'src/embed.c', native : true)
default_case_c = custom_target('default_case',
  input : 'share/cases/paper.cfg',
  output : 'default_case.c',
  command : [embed, 'shockopt_default_case', '@INPUT@', '@OUTPUT@'])

# model/ I/O library: case files (libconfig), CSV, the damper as an opt/ problem
# and its result writers.  Used by the CLI (src/) and the TUI (ui/) alike.
caseio_lib = static_library('shockcaseio',
  'model/case_io.c', 'model/csv.c', 'model/damper_problem.c', default_case_c,
  include_directories : inc,
  dependencies : [config_dep, model_dep, opt_dep])
caseio_dep = declare_dependency(link_with : caseio_lib, include_directories : inc,
  dependencies : [config_dep, model_dep, opt_dep])

# ui/: the ncurses front end
ui_lib = static_library('shockui', 'ui/tui.c', 'ui/app.c', 'ui/keymap.c', 'ui/jobs.c',
  'ui/screen_design.c', 'ui/screen_bands.c', 'ui/screen_model.c', 'ui/screen_opt.c',
  'ui/screen_pareto.c', 'ui/screen_plots.c',
  include_directories : inc,
  dependencies : [ncurses_dep, caseio_dep, model_dep, opt_dep, plot_dep, thread_dep])

shockopt = executable('shockopt',
  'src/main.c', 'src/cli_case.c', 'src/cli_eval.c', 'src/cli_fit.c', 'src/cli_vib.c', 'src/cli_opt.c',
  link_with : ui_lib,
  dependencies : [caseio_dep, model_dep, opt_dep, plot_dep, ncurses_dep, thread_dep],
  install : true)

subdir('tests')
subdir('bench')
install_man('share/shockopt.1')
