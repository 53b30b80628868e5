# Fuzzing (issue 17): libFuzzer harnesses for every reader of user files and
# packets, with seed corpora and regression files in corpus/<harness>/.
#  - always: each harness replays its corpus as a normal test (suite
#    'fuzz-replay'), so every regression file runs in the normal and the
#    sanitizer builds;
#  - with -Dfuzz=true (CC=clang; tools/bootstrap test): libFuzzer runs each
#    harness under the build's sanitizers (suite 'fuzz') for a fixed number
#    of inputs from a fixed seed (the fourth column: about 20 s each on the
#    2-core CI machine, idle), so that CI tries exactly the inputs a local
#    run tries; fuzz_seconds is then a safety cap only.  Campaigns for new
#    inputs: see run-fuzz.sh (UMBRA_FUZZ_SEED=0 UMBRA_FUZZ_RUNS=0).
fuzz_inc = include_directories('../../src')
fuzz_harnesses = [
  # name, dependencies, extra sources, libFuzzer runs (inputs) in the suite
  ['mesh', [umbra_prep_dep], [], 4000],
  ['table', [umbra_rt_dep], [], 3000000],
  ['readers', [umbra_rt_dep], [], 150000],
  ['jb2008', [umbra_rt_dep], [], 400000],
  ['hwm14', [umbra_rt_dep], [], 8000],
  ['hwm93', [umbra_rt_dep], [], 20000],
  ['albedo', [umbra_prep_dep], [], 250000],
  ['hil', [umbra_rt_dep], [], 200000],
  ['scenario', [umbra_rt_dep, glib_dep], files('../../src/scenario.c'), 140000],
]
foreach h : fuzz_harnesses
  corpus = meson.current_source_dir() / 'corpus' / h[0]
  exe = executable('replay-' + h[0], 'fuzz-' + h[0] + '.c', 'replay.c', h[2],
    dependencies: h[1], include_directories: fuzz_inc)
  test('fuzz-replay-' + h[0], exe, args: [corpus], protocol: 'tap', env: test_env,
    suite: 'fuzz-replay', timeout: 600)
  if get_option('fuzz')
    fexe = executable('fuzz-' + h[0], 'fuzz-' + h[0] + '.c', h[2],
      dependencies: h[1], include_directories: fuzz_inc,
      c_args: ['-fsanitize=fuzzer'], link_args: ['-fsanitize=fuzzer'])
    test('fuzz-' + h[0], find_program('run-fuzz.sh'),
      args: [fexe, corpus, meson.current_build_dir() / 'work-' + h[0],
             get_option('fuzz_seconds').to_string(), h[3].to_string()],
      env: test_env, suite: 'fuzz', is_parallel: false,
      timeout: get_option('fuzz_seconds') * 6 + 120)
  endif
endforeach
