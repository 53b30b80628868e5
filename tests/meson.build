# One GTest program per module, TAP protocol.  Add a module's test name to
# the list of its layer; tests/test-<name>.c is built and run.
test_env = environment()
test_env.set('UMBRA_SOURCE_DIR', meson.project_source_root())
test_env.set('UMBRA_BUILD_DIR', meson.project_build_root())
test_env.set('UMBRA_EXE', umbra_exe.full_path())
test_env.set('G_TEST_SRCDIR', meson.current_source_dir())
test_env.set('G_TEST_BUILDDIR', meson.current_build_dir())
test_env.set('G_DEBUG', 'fatal-criticals')
test_env.set('OMPI_ALLOW_RUN_AS_ROOT', '1')
test_env.set('OMPI_ALLOW_RUN_AS_ROOT_CONFIRM', '1')
if get_option('b_sanitize') != 'none'
  # long simulations shorten themselves there (test-sim-telescope-flex)
  test_env.set('UMBRA_TEST_SANITIZED', '1')
endif

# The example flight-software controller (examples/controller), loaded by umbra sim --controller.
example_controller = shared_module('pd_controller', '../examples/controller/pd_controller.c',
  include_directories: public_inc, name_prefix: '')
test_env.set('UMBRA_EXAMPLE_CONTROLLER', example_controller.full_path())

# runtime layer (libm + ERFA)
rt_tests = [
  'vecmath',
  'cnum',
  'harris-priester',
  'spaceweather',
  'jb2008-indices',
  'jb2008',
  'table',
  'table-x',
  'nrlmsise',
  'dynamics',
  'multibody',
  'controller',
  'hil',
  'hostile-decoders',
  'sim',
  'sim-speed-ratio',
  'star-tracker',
  'imu',
  'imu-coning',
  'imu-sim',
  'actuators',
  'sensors',
  'thrusters',
  'mission-albedo',
  'wheels',
  'wheel-noise',
  'sha256',
  'srp',
  'albedo',
  'albedo-flat',
  'albedo-patches',
  'drag',
  'time',
  'frames',
  'orbit',
  'ephem',
  'eclipse',
  'gravity',
  'igrf',
  'tsyganenko',
  'tsyganenko-t96',
  'pointing',
  'montecarlo',
  'hwm14',
  'hwm14-model',
  'hwm93',
  'mekf',
]
# preprocessing layer
prep_tests = [
  'locale',
  'scene',
  'illum',
  'shadow-exact',
  'orient',
  'tablegen',
  'joint-table',
  'mesh',
  'mesh-import',
  'material',
  'validate',
  'albedo-prep',
]
# rendering layer
render_tests = [
  'render',
]
# command-line tool (tests run the umbra executable)
tool_tests = [
  'check',
  'render-cli',
  'tables-cli',
  'tables-adaptive',
  'joint-table-cli',
  'table-check-x',
  'info',
  'table-cmd',
  'table-spad',
  'table-readers',
  'hdf5',
  'plot',
  'env-atmos',
  'env-ephem-cli',
  'env-field',
  'env-tsyganenko',
  'jb2008-cli',
  'hwm14-cli',
  'hwm14-sim',
  'hwm93-sim',
  'sim-cli',
  'albedo-dspose',
  'sim-hil',
  'hostile-cli',
  'sim-components',
  'sim-strict',
  'sim-area',
  'analyze',
  'sim-telescope',
  'slew',
  'sim-srp-unload',
  'mission-propellant',
  'mission-nanosat',
  'mission-telescope',
  'sim-multibody',
  'sim-multibody-tables',
  'sim-multibody-prop',
  'sim-telescope-flex',
  'sim-spin-slosh',
  'cli-tour',
  'cli-numbers',
]

foreach t : rt_tests
  exe = executable('test-' + t, 'test-' + t + '.c', dependencies: [umbra_rt_dep, glib_dep])
  test(t, exe, protocol: 'tap', args: ['--tap'], env: test_env, suite: 'rt', timeout: 300)
endforeach
foreach t : prep_tests
  exe = executable('test-' + t, 'test-' + t + '.c', dependencies: [umbra_prep_dep, glib_dep])
  test(t, exe, protocol: 'tap', args: ['--tap'], env: test_env, suite: 'prep', timeout: 300)
endforeach
foreach t : render_tests
  exe = executable('test-' + t, 'test-' + t + '.c', dependencies: [umbra_render_dep, glib_dep])
  test(t, exe, protocol: 'tap', args: ['--tap'], env: test_env, suite: 'render', timeout: 300)
endforeach
foreach t : tool_tests
  exe = executable('test-' + t, 'test-' + t + '.c', dependencies: [umbra_rt_dep, glib_dep])
  test(t, exe, protocol: 'tap', args: ['--tap'], env: test_env, suite: 'tool', timeout: 600,
    depends: [umbra_exe, umbra_modules, example_controller])
endforeach
# Earth infrared through the materials' infrared properties (umb_surface_ir and the umbra CLI)
exe = executable('test-earth-ir', 'test-earth-ir.c', dependencies: [umbra_prep_dep, glib_dep])
test('earth-ir', exe, protocol: 'tap', args: ['--tap'], env: test_env, suite: 'tool', timeout: 600,
  depends: [umbra_exe, umbra_modules])
# D-SPOSE grids of ../shared/data/earth-ir (internal reference data): skipped
# (exit 77) where absent (UMBRA_EARTH_IR_DIR, default /work/shared/data/earth-ir)
exe = executable('test-albedo-dspose-files', 'test-albedo-dspose-files.c', dependencies: [umbra_rt_dep])
test('albedo-dspose-files', exe, env: test_env, suite: 'rt', timeout: 300)
# JB2008 readers on SET's restricted index files: skipped (exit 77) where they
# are absent (UMBRA_JB2008_DIR, default /work/shared/data/atmosphere/jb2008)
exe = executable('test-jb2008-files', 'test-jb2008-files.c', dependencies: [umbra_rt_dep, glib_dep])
test('jb2008-files', exe, env: test_env, suite: 'rt', timeout: 300)
# man pages current (man/meson.build): every command has a page with every option
exe = executable('test-man', 'test-man.c', dependencies: [umbra_rt_dep, glib_dep],
  c_args: '-DUMBRA_VERSION_FOR_TEST="' + meson.project_version() + '"')
man_test_env = test_env
man_test_env.set('UMBRA_MAN_DIR', meson.project_build_root() / 'man')
test('man', exe, protocol: 'tap', args: ['--tap'], env: man_test_env, suite: 'tool', timeout: 300,
  depends: [umbra_exe, umbra_modules, man_target])
# The installed SDK: meson install --destdir, the prefix moved, the installed
# tool and examples/third-party run from elsewhere (not in sanitizer builds:
# the example is built with the plain compiler against the installed libraries)
if get_option('b_sanitize') == 'none'
  install_test_env = test_env
  install_test_env.set('UMBRA_MESON', find_program('meson').full_path())
  install_test_env.set('UMBRA_PREFIX', get_option('prefix'))
  install_test_env.set('UMBRA_LIBDIR', get_option('libdir'))
  install_test_env.set('UMBRA_CC', cc.cmd_array()[0])
  install_depends = [umbra_exe, umbra_modules, libumbra_rt, libumbra_prep, libumbra_render, man_target]
  if have_gui and is_variable('studio_exe')
    install_depends += studio_exe
  endif
  exe = executable('test-install', 'test-install.c', dependencies: [umbra_rt_dep, glib_dep])
  test('install', exe, protocol: 'tap', args: ['--tap'], env: install_test_env, suite: ['tool', 'slow'],
    timeout: 900, depends: install_depends, is_parallel: false)
endif
# umbra mc: 100-case campaigns on 1 and 2 workers (and 2 MPI ranks with the mpi feature)
exe = executable('test-mc', 'test-mc.c', dependencies: [umbra_rt_dep, glib_dep],
  c_args: '-DUMBRA_TEST_MPI=' + (mpi_dep.found() ? '1' : '0'))
test('mc', exe, protocol: 'tap', args: ['--tap'], env: test_env, suite: 'tool', timeout: 600,
  depends: [umbra_exe, umbra_modules])
# umbra tables under mpirun (2 ranks): only with the mpi feature
if mpi_dep.found()
  exe = executable('test-tables-mpi', 'test-tables-mpi.c', dependencies: [umbra_rt_dep, glib_dep])
  test('tables-mpi', exe, protocol: 'tap', args: ['--tap'], env: test_env, suite: 'tool',
    timeout: 600, depends: [umbra_exe, umbra_modules])
endif

# Umbra Studio's document model (gui/studio-doc.c, no GTK): every configuration
exe = executable('test-studio-doc', 'test-studio-doc.c', '../gui/studio-doc.c', '../gui/studio-num.c',
  dependencies: [umbra_prep_dep, glib_dep])
test('studio-doc', exe, protocol: 'tap', args: ['--tap'], env: test_env, suite: 'prep', timeout: 300)
# Umbra Studio under its own Xvfb (suite 'gui'): only with the gui feature
if have_gui and is_variable('studio_exe')
  studio_test_env = test_env
  studio_test_env.set('UMBRA_STUDIO_EXE', studio_exe.full_path())
  foreach t : ['studio', 'studio-pointer', 'studio-locale', 'hostile-studio']
    exe = executable('test-' + t, 'test-' + t + '.c', 'studio-harness.c',
      dependencies: [umbra_prep_dep, glib_dep, gtk_dep, json_glib_dep])
    test(t, exe, protocol: 'tap', args: ['--tap'], env: studio_test_env, suite: 'gui', timeout: 300,
      depends: studio_exe)
  endforeach
  # its desktop entry, icon and AppStream metadata (no display needed)
  exe = executable('test-studio-desktop', 'test-studio-desktop.c', dependencies: [umbra_rt_dep, glib_dep, gtk_dep])
  test('studio-desktop', exe, protocol: 'tap', args: ['--tap'], env: test_env, suite: 'gui')
  # its force-map plots drawn into memory (cairo, no display): locale, narrow titles
  exe = executable('test-studio-plot', 'test-studio-plot.c', '../gui/studio-plot.c', '../gui/studio-num.c',
    include_directories: include_directories('../gui'), dependencies: [umbra_rt_dep, glib_dep, gtk_dep])
  test('studio-plot', exe, protocol: 'tap', args: ['--tap'], env: test_env, suite: 'gui')
endif

# Benchmarks (meson benchmark(), never timed unit tests).
bench_programs = [
  ['mesh', [umbra_prep_dep, glib_dep]],
  ['material', [umbra_prep_dep, glib_dep]],
  ['sim', [umbra_rt_dep, glib_dep]],
  ['multibody', [umbra_rt_dep]],
  ['sim-multibody', [umbra_rt_dep, glib_dep]],
  ['render', [umbra_render_dep, glib_dep]],
  ['check', [umbra_prep_dep, glib_dep]],
  ['illum', [umbra_prep_dep, glib_dep]],
  ['table', [umbra_rt_dep]],
  ['joint-table', [umbra_rt_dep]],
  ['cnum', [umbra_rt_dep]],
  ['tables', [umbra_prep_dep, declare_dependency(include_directories: include_directories('../lib/prep'))]],
  ['atmos', [umbra_rt_dep]],
  ['env-ephem', [umbra_rt_dep]],
  ['gravity', [umbra_rt_dep]],
  ['igrf', [umbra_rt_dep]],
  ['tsyganenko', [umbra_rt_dep]],
  ['hwm14', [umbra_rt_dep, glib_dep]],
  ['hwm93', [umbra_rt_dep]],
  ['albedo', [umbra_rt_dep]],
  ['startup', []],
  ['telescope', [umbra_rt_dep, glib_dep]],
]
foreach b : bench_programs
  exe = executable('bench-' + b[0], 'bench-' + b[0] + '.c', dependencies: b[1])
  benchmark(b[0], exe, env: test_env, timeout: 3600, depends: [umbra_exe, umbra_modules])
  if b[0] == 'tables'
    # exact shadows against the sampled default (bench-tables.c (d))
    benchmark('tables-exact', exe, args: ['--exact-only'], env: test_env, timeout: 3600)
    # adaptive sampling across directions against uniform and exact (bench-tables.c (e))
    benchmark('tables-adaptive', exe, args: ['--adaptive-only'], env: test_env, timeout: 3600)
  endif
endforeach

# libFuzzer harnesses and the replay of their corpora (tests/fuzz/meson.build)
subdir('fuzz')
