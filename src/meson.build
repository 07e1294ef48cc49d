aesim_sources = files(
  'error.c',
  'polar.c',
  'h5out.c',
  'output.c',
  'scenario.c',
  'aero_common.c',
  'aero_quasi_steady.c',
  'aero_unsteady.c',
  'gust.c',
  'aero_registry.c',
  'model.c',
  'simulate.c',
  'run.c',
  'linear.c',
  'linear_sweep.c',
  'linear_report.c',
  'theodorsen.c',
  'events.c',
  'parallel.c',
  'compare.c',
  'sweep.c',
)
aesim_deps = [m_dep, thread_dep, sundials_dep, lapacke_dep, blas_dep, hdf5_dep]

# All objects, for white-box tests; the shared library exports only AE_API symbols.
aesim_core = static_library('aesim_core', aesim_sources,
  include_directories : inc, dependencies : aesim_deps, pic : true)
libaesim = shared_library('aesim', link_whole : aesim_core,
  include_directories : inc, dependencies : aesim_deps, version : meson.project_version(),
  install : true)
aesim_dep = declare_dependency(link_with : aesim_core, include_directories : inc,
  dependencies : aesim_deps)

# The command-line program (src/cli/): argument parsing, terminal and JSON output, using only
# the library's public API. Defined here so that it is built as build/src/aesim.
aesim_cli_sources = files('cli/main.c', 'cli/cli.c', 'cli/cli_run.c', 'cli/cli_linear.c',
  'cli/cli_compare.c', 'cli/cli_sweep.c', 'cli/cli_progress.c', 'cli/json.c')
aesim_exe = executable('aesim', aesim_cli_sources,
  include_directories : inc, link_with : libaesim, dependencies : [m_dep],
  install : true)
install_subdir('../include/aesim', install_dir : get_option('includedir'))
