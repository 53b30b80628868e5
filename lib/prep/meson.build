# Preprocessing library: runtime + assimp + Embree (+ GLib key files, OpenMP).
prep_sources = files(
  'mesh.c',
  'scene.c',
  'illum.c',
  'illum_cull.c',
  'orient.c',
  'tablegen.c',
  'mesh_load.c',
  'material.c',
  'mesh_validate.c',
  'mesh_export.c',
)

prep_deps = [umbra_rt_dep, glib_dep, assimp_dep, embree_dep, thread_dep]
if omp_dep.found()
  prep_deps += omp_dep
endif

umbra_prep = static_library('umbra-prep', prep_sources,
  include_directories: [public_inc, config_inc],
  dependencies: prep_deps,
  pic: true)

umbra_prep_dep = declare_dependency(link_with: umbra_prep,
  include_directories: [public_inc, config_inc],
  dependencies: prep_deps)
