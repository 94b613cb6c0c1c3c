project('sphinxpy', 'c', 'fortran',
  version: '0.1.0',
  license: 'BSD-3-Clause',
  meson_version: '>= 1.4.0',
  default_options: [
    'buildtype=release',
    'b_ndebug=if-release',
    'warning_level=1',
    'fortran_std=f2018',
    'b_lto=true',
  ],
)

py = import('python').find_installation(pure: false)
py_dep = py.dependency()
np_dep = dependency('numpy')

incdir_f2py = run_command(py,
  ['-c', 'import os; os.chdir(".."); import numpy.f2py; print(numpy.f2py.get_include())'],
  check: true,
).stdout().strip()
# -I rather than include_directories(): the virtual environment (and so numpy's
# f2py headers) may live inside the source tree, which include_directories refuses.
f2py_dep = declare_dependency(compile_args: ['-I' + incdir_f2py])
fortranobject_c = incdir_f2py / 'fortranobject.c'

omp_dep = dependency('openmp', required: get_option('openmp'))

# Scalar libm only: glibc pre-includes SIMD declarations of pow, exp, ... into every
# gfortran compilation, so a vectorised loop may call libmvec, whose results differ from the
# scalar functions in the last bit and with the vector width (SSE2, AVX2).  Without the
# pre-include (-nostdinc, with the intrinsic modules' folder given back) every loop calls
# the same correctly rounded function and results do not depend on vectorisation.
fc = meson.get_compiler('fortran')
if fc.get_id() == 'gcc'
  finclude = run_command(fc.cmd_array() + ['-print-file-name=finclude'], check: true).stdout().strip()
  add_project_arguments('-nostdinc', '-fintrinsic-modules-path', finclude, language: 'fortran')
  # Let the pair helpers (pair_kernel, viscosity: ~45 insns, above GCC's default limit of
  # automatic inlining) be inlined into the pair loops, across modules (LTO).
  add_project_arguments('--param=max-inline-insns-auto=64', language: 'fortran')
  # Floating-point operations do not trap (no -ffpe-trap): the vectoriser may then evaluate
  # both sides of a masked select (the kernel's branches, the viscosity of receding pairs).
  # No value changes: rounding, NaN and infinity are as before (regression checksums).
  add_project_arguments('-fno-trapping-math', language: 'fortran')
  # No fused multiply-add: x*y + z rounds twice, as on SSE2, so that the results are the same
  # bits on every instruction set (regression checksums; FMA is baseline on AArch64).
  add_project_arguments('-ffp-contract=off', language: 'fortran')
  # Instruction set (option isa, docs/benchmarks.md): x86-64-v3 gives the vectorised pair
  # loops AVX2's 4-wide sqrt, div and gathers.  -mno-fma because GCC 12's vectoriser forms
  # fused multiply-add/subtract pairs (vfmsubadd) even with -ffp-contract=off, which changed
  # the 2D artificial-stress checksums.  No reduction is vectorised (no -ffast-math, no omp
  # simd reductions), so the vector width changes no sum.  The flags are repeated at the link
  # because the link-time optimiser generates the code.
  isa = get_option('isa')
  if isa == 'auto'
    isa = 'baseline'
    if host_machine.cpu_family() == 'x86_64' and not meson.is_cross_build()
      cc = meson.get_compiler('c')
      runs_v3 = cc.run('int main(void) { __builtin_cpu_init(); return !__builtin_cpu_supports("x86-64-v3"); }',
                       name: 'build machine runs x86-64-v3')
      if runs_v3.compiled() and runs_v3.returncode() == 0
        isa = 'x86-64-v3'
      endif
    endif
  endif
  if isa == 'x86-64-v3'
    add_project_arguments('-march=x86-64-v3', '-mno-fma', language: 'fortran')
    add_project_link_arguments('-march=x86-64-v3', '-mno-fma', language: 'fortran')
  endif
  message('Fortran core instruction set: ' + isa)
endif

subdir('fortran')

install_subdir('sphinxpy', install_dir: py.get_install_dir())
