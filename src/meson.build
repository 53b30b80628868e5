# The umbra command-line tool: one file per subcommand, no physics here.
#
# The executable holds the commands that need only the runtime (table, env,
# sim), so that a query starts in milliseconds; the commands that need
# assimp/Embree, the renderer (OSMesa/LLVM) or cairo are modules that
# src/umbra.c loads when they run (tool_module_run).  Add a command's file to
# the list of the libraries it needs.
# Everything the executable runs itself, in a static library that the
# modules link too (each takes only the objects it calls).
tool_common_sources = files(
  'tool_util.c',
  'tool_options.c',
  'tool_signal.c',
  'tool_paths.c',
  'tool_hdf5.c',
  'json.c',
  'csv_read.c',
  'cmd_env.c',
  'cmd_table.c',
  'table_info.c',
  'table_get.c',
  'table_export.c',
  'env_msis.c',
  'env_jb2008.c',
  'cmd_env_hwm.c',
  'env_harris_priester.c',
  'env_epoch.c',
  'env_time.c',
  'env_frames.c',
  'env_body.c',
  'env_eclipse.c',
  'env_albedo.c',
  'env_gravity.c',
  'env_igrf.c',
  'env_tsyganenko.c',
  'scenario.c',
  'sim_build.c',
  'sim_build_env.c',
  'sim_multibody.c',
  'sim_output.c',
  'sim_hil.c',
  'cmd_sim.c',
  'analyze.c',
  'analyze_psd.c',
  'cmd_analyze.c',
)
# module umbra-hdf5: the HDF5 writers (libhdf5 brings curl, TLS, Kerberos:
# 40 libraries and 10 MiB at start-up); src/tool_hdf5.c loads it on use.
hdf5_module_sources = files(
  'h5_util.c',
  'albedo_hdf5.c',
  'table_hdf5.c',
  'sim_hdf5.c',
)
# module umbra-mesh: commands on meshes (assimp, Embree, MPI)
mesh_module_sources = files(
  'cmd_info.c',
  'cmd_fix.c',
  'cmd_tables.c',
  'table_check.c',
)
# module umbra-draw: the commands that draw (OSMesa)
draw_module_sources = files(
  'cmd_check.c',
  'cmd_render.c',
)
# module umbra-mc: Monte Carlo campaigns (MPI)
mc_module_sources = files(
  'cmd_mc.c',
)
# module umbra-plot: plots (cairo)
plot_module_sources = files(
  'cmd_plot.c',
  'plot_hist.c',
  'plot_util.c',
  'plot_table.c',
  'plot_series.c',
  'cmd_star_image.c',
)
# module umbra-albedo: albedo data preparation (lib/prep) and its maps (cairo)
albedo_module_sources = files(
  'cmd_albedo.c',
  'albedo_draw.c',
  'plot_util.c',
)

tool_inc = [public_inc, config_inc]
umbra_tool_common = static_library('umbra-tool-common', tool_common_sources,
  include_directories: tool_inc, dependencies: [glib_dep, rt_deps, fftw_dep], pic: true)
# Modules are self-contained: an unresolved symbol fails the link, not the dlopen.
module_link_args = get_option('b_sanitize') == 'none' ? ['-Wl,--no-undefined'] : []
umbra_tool_mesh = static_library('umbra-tool-mesh', 'tool_mesh.c',
  include_directories: tool_inc, dependencies: [glib_dep, prep_ext_deps, rt_deps], pic: true)

tool_deps = [libumbra_rt_dep, glib_dep, fftw_dep, dependency('dl', required: false)]

# Sanitizer builds only: LeakSanitizer's tracer crashes (signal 11) on the
# dynamic TLS of libraries that a dlopen'd module brings in (OpenMP/TBB of
# umbra-mesh), so there the executable loads the modules' libraries at start.
tool_link_args = []
if get_option('b_sanitize') != 'none'
  tool_deps += [libumbra_render_dep, libumbra_prep_dep, prep_ext_deps]
  if mpi_dep.found()
    tool_deps += mpi_dep
  endif
  tool_link_args += '-Wl,--no-as-needed'
endif

umbra_exe = executable('umbra', 'umbra.c',
  include_directories: tool_inc,
  link_with: umbra_tool_common,
  link_args: tool_link_args,
  dependencies: tool_deps,
  install_rpath: umbra_exe_rpath,
  install: true)

mesh_deps = [libumbra_prep_dep, glib_dep]
if mpi_dep.found()
  mesh_deps += mpi_dep
endif
mc_deps = [libumbra_rt_dep, glib_dep]
if mpi_dep.found()
  mc_deps += mpi_dep
endif
plot_deps = [libumbra_rt_dep, glib_dep]
if cairo_dep.found()
  plot_deps += cairo_dep
  # umbra plot calls FcFini() at the end so that leak checkers stay quiet
  fontconfig_dep = dependency('fontconfig', required: false)
  if fontconfig_dep.found()
    plot_deps += fontconfig_dep
  endif
endif
albedo_deps = [libumbra_prep_dep, glib_dep]
if cairo_dep.found()
  albedo_deps += cairo_dep
  if fontconfig_dep.found()
    albedo_deps += fontconfig_dep
  endif
  if webpmux_dep.found()
    albedo_deps += [webpmux_dep, dependency('libwebp')]
  endif
endif
# name: [sources, static tool libraries, dependencies]
module_specs = {
  'umbra-mesh': [mesh_module_sources, [umbra_tool_mesh, umbra_tool_common], mesh_deps],
  'umbra-draw': [draw_module_sources, [umbra_tool_mesh, umbra_tool_common], [libumbra_render_dep, glib_dep]],
  'umbra-plot': [plot_module_sources, [umbra_tool_common], plot_deps],
  'umbra-mc': [mc_module_sources, [umbra_tool_common], mc_deps],
  'umbra-albedo': [albedo_module_sources, [umbra_tool_common], albedo_deps],
  'umbra-hdf5': [hdf5_module_sources, [umbra_tool_common], [libumbra_rt_dep, glib_dep, hdf5_dep]],
}
umbra_modules = []
foreach name, spec : module_specs
  umbra_modules += shared_module(name, spec[0],
    name_prefix: '',
    include_directories: tool_inc,
    link_with: spec[1],
    dependencies: spec[2],
    link_args: module_link_args,
    install_rpath: umbra_module_rpath,
    install_dir: umbra_moduledir,
    install: true)
endforeach
