!> Equation-of-state dispatcher: pressure and sound speed of every particle,
!! evaluated before the pair loop (one select case per particle on the EOS of
!! its material).  Each EOS module offers one elemental point routine.
!!
!! Material table: eos_id(nmat) holds the EOS code of each material and
!! matpar(npar, nmat) its constants in internal units (cm-g-us); the slot
!! layout of each EOS is declared with the model (sphinxpy/physics/eos.py) and generated
!! into sph_codes.
module eos
 use sph_kinds, only: dp, min_parallel
 use utils_ieee, only: ieee_nan
 use sph_codes, only: code_eos_ideal_gas, code_eos_gruneisen, code_eos_tillotson, ideal_gamma, &
                      grun_rho0, grun_c0, grun_s, grun_gamma0, grun_gamma_a, till_rho0, till_a, &
                      till_b, till_bulk_a, till_bulk_b, till_alpha, till_beta, till_e0, &
                      till_eiv, till_ecv
 use eos_ideal, only: ideal_gas
 use eos_gruneisen, only: gruneisen
 use eos_tillotson, only: tillotson
 implicit none
 private
 public :: eos_update

contains

 !> Pressure p [Mbar] and sound speed cs [cm/us] of n particles from rho and e.
 subroutine eos_update(n, nmat, npar, mat, eos_id, matpar, rho, e, p, cs)
  integer, intent(in) :: n, nmat, npar
  integer, intent(in) :: mat(n)            !< 0-based material index of each particle
  integer, intent(in) :: eos_id(nmat)
  real(dp), intent(in) :: matpar(npar, nmat), rho(n), e(n)
  real(dp), intent(out) :: p(n), cs(n)
  integer :: i, k

  !$omp parallel do default(none) schedule(static) private(k) if(n >= min_parallel) &
  !$omp shared(cs, e, eos_id, mat, matpar, n, p, rho)
  do i = 1, n
   k = mat(i) + 1
   select case (eos_id(k))
   case (code_eos_ideal_gas)
    call ideal_gas(rho(i), e(i), matpar(ideal_gamma, k), p(i), cs(i))
   case (code_eos_gruneisen)
    call gruneisen(rho(i), e(i), matpar(grun_rho0, k), matpar(grun_c0, k), matpar(grun_s, k), &
                   matpar(grun_gamma0, k), matpar(grun_gamma_a, k), p(i), cs(i))
   case (code_eos_tillotson)
    call tillotson(rho(i), e(i), matpar(till_rho0, k), matpar(till_a, k), matpar(till_b, k), &
                   matpar(till_bulk_a, k), matpar(till_bulk_b, k), matpar(till_alpha, k), &
                   matpar(till_beta, k), matpar(till_e0, k), matpar(till_eiv, k), &
                   matpar(till_ecv, k), p(i), cs(i))
   case default
    p(i) = ieee_nan()
    cs(i) = p(i)
   end select
  enddo
  !$omp end parallel do
 end subroutine eos_update

end module eos
