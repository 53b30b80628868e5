# Preprocessing library: runtime + assimp + Embree (+ GLib key files, OpenMP).
prep_sources = files(
  'mesh.c',
  'scene.c',
  'illum.c',
  'illum_cull.c',
  'shadow_exact.c',
  'orient.c',
  'tablegen.c',
  'tablegen_adaptive.c',
  'tablegen_check.c',
  'joint.c',
  'mesh_load.c',
  'mesh_prescan.c',
  'mesh_import.c',
  'material.c',
  'mesh_validate.c',
  'mesh_export.c',
  'albedo_daily.c',
  'albedo_average.c',
)

prep_ext_deps = [glib_dep, assimp_dep, embree_dep, thread_dep]
if omp_dep.found()
  prep_ext_deps += omp_dep
endif

# Internals (static, for the tests) and the installed libumbra-prep.so.0 of
# the same objects; the static library does not carry the runtime's objects,
# so the shared one links libumbra-rt.so instead of copying it.
umbra_prep = static_library('umbra-prep', prep_sources,
  include_directories: [public_inc, config_inc],
  dependencies: prep_ext_deps + rt_deps,
  pic: true)

umbra_prep_dep = declare_dependency(link_with: [umbra_prep, umbra_rt],
  include_directories: [public_inc, config_inc],
  dependencies: prep_ext_deps + rt_deps)

libumbra_prep = shared_library('umbra-prep',
  link_whole: umbra_prep,
  link_with: libumbra_rt,
  dependencies: prep_ext_deps + rt_deps,
  version: umbra_lib_version, soversion: umbra_soversion,
  install_rpath: umbra_lib_rpath,
  install: true)

libumbra_prep_dep = declare_dependency(link_with: [libumbra_prep, libumbra_rt],
  include_directories: [public_inc, config_inc],
  dependencies: [glib_dep])

pkg.generate(libumbra_prep,
  name: 'umbra-prep',
  filebase: 'umbra-prep',
  description: 'Umbra preprocessing: mesh import and validation, illumination masks, force/torque table generation',
  requires: ['umbra-rt'],
  requires_private: [assimp_dep, glib_dep],
  libraries_private: ['-lembree3'])
