# Benchmarks: built with the project, run on demand (never by meson test).
bench_eval = executable('bench_eval', 'bench_eval.c',
  include_directories : inc, dependencies : [caseio_dep, model_dep])
bench_psd = executable('bench_psd', 'bench_psd.c',
  include_directories : inc, dependencies : [caseio_dep, model_dep])
bench_opt = executable('bench_opt', 'bench_opt.c',
  include_directories : inc, dependencies : [opt_dep])
bench_damper_opt = executable('bench_damper_opt', 'bench_damper_opt.c',
  include_directories : inc, dependencies : [caseio_dep, model_dep, opt_dep])
bench_psd_se = executable('bench_psd_se', 'bench_psd_se.c',
  include_directories : inc, dependencies : [caseio_dep, model_dep])
