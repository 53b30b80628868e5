# Rendering library: one GL 3.3 core drawing module (function pointers resolved
# per back end), the OSMesa off-screen back end and PNG writing.
render_sources = files(
  'gl_draw.c',
  'font.c',
  'render.c',
)

render_deps = [umbra_prep_dep, png_dep]

if have_osmesa
  render_sources += files(
    'osmesa.c',
    'png_write.c',
    'png_read.c',
  )
  render_deps += osmesa_dep
endif

umbra_render = static_library('umbra-render', render_sources,
  include_directories: [public_inc, config_inc],
  dependencies: render_deps,
  pic: true)

umbra_render_dep = declare_dependency(link_with: umbra_render,
  include_directories: [public_inc, config_inc],
  dependencies: render_deps)
