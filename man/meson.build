# Man pages of umbra, each command and umbra-studio, generated from their
# --help by tools/make-man.py at build time.  A new command needs its page
# here; tests/test-man.c fails when a command has no page or a page misses
# an option of the current --help.
man_pages = [
  'umbra',
  'umbra-info', 'umbra-check', 'umbra-fix', 'umbra-tables', 'umbra-render', 'umbra-plot', 'umbra-star-image', 'umbra-sim', 'umbra-analyze',
  'umbra-mc',
  'umbra-table', 'umbra-table-info', 'umbra-table-get', 'umbra-table-check', 'umbra-table-export',
  'umbra-table-merge',
  'umbra-env', 'umbra-env-msis', 'umbra-env-harris-priester', 'umbra-env-time', 'umbra-env-frames',
  'umbra-env-sun', 'umbra-env-moon', 'umbra-env-eclipse', 'umbra-env-albedo', 'umbra-env-gravity',
  'umbra-env-igrf', 'umbra-env-tsyganenko', 'umbra-env-jb2008', 'umbra-env-hwm',
  'umbra-albedo', 'umbra-albedo-average', 'umbra-albedo-convert', 'umbra-albedo-info',
  'umbra-albedo-render', 'umbra-albedo-export',
]
man_cmd = [find_program('python3'), files('../tools/make-man.py'), '--umbra', umbra_exe,
  '--version', meson.project_version(), '-o', '@OUTDIR@']
man_depends = [umbra_modules]
if have_gui and is_variable('studio_exe')
  man_pages += 'umbra-studio'
  man_cmd += ['--studio', studio_exe]
  man_depends += studio_exe
endif
man_outputs = []
foreach p : man_pages
  man_outputs += p + '.1'
endforeach
man_target = custom_target('man-pages',
  output: man_outputs,
  command: man_cmd + man_pages,
  depends: man_depends,
  build_by_default: true,
  install: true,
  install_dir: get_option('mandir') / 'man1')
