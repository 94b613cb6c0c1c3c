# Internal modules: never read by f2py.  Meson scans `use` statements and orders module
# compilation itself.  generated/ holds what sphinxpy/physics/codegen.py writes from the
# package declarations (tools/generate.py; a test checks it is current).
core_lib = static_library('sphinx_fcore',
  'core/sph_kinds.f90',
  'core/utils_ieee.f90',
  'core/utils_tensor.f90',
  'generated/sph_codes.f90',
  'generated/sph_state.f90',
  'kernel/kernel_cubic.f90',
  'kernel/kernels.f90',
  'boundary/bnd_ghosts.f90',
  'contact/contact.f90',
  'damage/damage_pairs.f90',
  'geometry/geom_hoop.f90',
  'neigh/neigh_cells.f90',
  'eos/eos_ideal.f90',
  'eos/eos_gruneisen.f90',
  'eos/eos_tillotson.f90',
  'eos/eos.f90',
  'strength/strength_epp.f90',
  'strength/strength_jc.f90',
  'strength/strength_sg.f90',
  'strength/strength_bp.f90',
  'strength/strength.f90',
  'damage/damage_point.f90',
  'damage/damage_step.f90',
  'hydro/renormalise.f90',
  'hydro/pass1_sph.f90',
  'hydro/mls.f90',
  'hydro/pass1_mls.f90',
  'hydro/artificial_stress.f90',
  'hydro/pair_kernel.f90',
  'hydro/viscosity.f90',
  'hydro/pair_cache.f90',
  'hydro/pair_blocks.f90',
  'damage/damage_bonds.f90',
  'hydro/pass2_sph.f90',
  'hydro/pass2_stress_difference.f90',
  'hydro/pass2_mls.f90',
  'hydro/conservative_smoothing.f90',
  'external/ext_gravity.f90',
  'integrate/step_derivs.f90',
  'integrate/step_leapfrog.f90',
  'integrate/step_timestep.f90',
  'integrate/step_watch.f90',
  'integrate/step_driver.f90',
  dependencies: omp_dep,
  pic: true,
)

# f2py reads only the thin API files (free-standing, explicit-shape routines): the
# generated stepping routines and the hand-written probes, into one module.  That yields
# exactly these two files (the .f one is empty but always written).
api_sources = ['generated/api_step.f90', 'api/api_probes.f90', 'api/api_kernels.f90']
core_src = custom_target('_coremodule',
  input: api_sources,
  output: ['_coremodule.c', '_core-f2pywrappers.f'],
  command: [py, '-m', 'numpy.f2py', '@INPUT@', '-m', '_core', '--lower',
            '--build-dir', '@OUTDIR@'],
)

py.extension_module('_core',
  [api_sources, core_src, fortranobject_c],
  dependencies: [py_dep, np_dep, f2py_dep, omp_dep],
  link_with: core_lib,
  # Keep the core's symbols local to the extension, so LTO inlines the kernel
  # into the pair loops instead of calling it through the PLT.
  link_args: ['-Wl,--exclude-libs,ALL'],
  install: true,
  subdir: 'sphinxpy',
)
