!> Strength dispatcher: the deviatoric stress rate with the Jaumann terms
!! (paper eq. 12, strain rate eq. 11, rotation rate eq. 14) and the von Mises
!! radial return (eqs. 15-17) of every particle, each material's shear modulus
!! and yield stress taken from its strength model with one select case (as the
!! EOS in eos.f90).  Each strength_* module offers a shear modulus and a yield
!! stress; the pieces the models share live here: the temperature from the
!! internal energy, T = T_room + e/c_v, and the plastic strain of the return,
!! d eps_p = (sqrt(3 J) - Y)/(3 mu) (the radial return of Wilkins 1964).
!! The plastic correction of a half kick (plastic_update) reduces the
!! equivalent stress q = sqrt(3 J) of the elastic predictor along S: to the yield
!! stress (radial return) for the rate-independent models, by the viscoplastic
!! relaxation for Bodner-Partom (strength_bp.f90).  Either way the plastic
!! strain and work per unit volume of the correction are those of a path at
!! fixed total strain, d eps_p = (q_trial - q)/(3 mu) and
!! dW_p = (q_trial^2 - q^2)/(6 mu).
!!
!! Strength table: str_id(nmat) holds the model code of each material and
!! spar(nspar, nmat) its constants in internal units (cm-g-us, Mbar, K), in the slot
!! order each model declares (sphinxpy/physics/strength.py, generated into sph_codes),
!! c_v [cm^2/us^2/K] and T_room [K] included for the models that need a temperature.
!! A material without strength has mu = Y = 0: its deviator stays zero.
!!
!! The deviator is a Voigt array (xx, yy, zz, xy, yz, xz).  All nine tensor
!! components enter J (eq. 16), the off-diagonal ones twice.  The velocity
!! gradient L(a,b) = dv^a/dx^b is zero along the absent dimensions, so in 1D
!! (uniaxial strain) S_yy = S_zz = -S_xx/2 evolve and in 2D (plane strain)
!! S_zz evolves, from the trace term of eq. 12.
module strength
 use sph_kinds, only: dp, min_parallel
 use utils_ieee, only: ieee_nan
 use utils_tensor, only: full_tensor
 use sph_codes, only: code_strength_epp, code_strength_johnson_cook, &
                      code_strength_steinberg_guinan, code_strength_bodner_partom, &
                      max_code_strength, jc_cv, jc_t_room, sg_cv, sg_t_room
 use strength_epp, only: epp_shear_modulus, epp_yield_stress
 use strength_jc, only: jc_shear_modulus, jc_yield_stress
 use strength_sg, only: sg_shear_modulus, sg_yield_stress
 use strength_bp, only: bp_shear_modulus, bp_hardness, bp_rate_invariant, bp_relaxed_stress
 implicit none
 private
 public :: stress_rates, longitudinal_speed, von_mises_return, shear_modulus, yield_stress, &
           second_invariant, plastic_return, temperature, plastic_update, viscoplastic_state

contains

 !> Temperature T = T_room + e/c_v [K] of a model with thermal slots (Johnson-Cook,
 !! Steinberg-Guinan); 0 for the others, which do not use it.
 pure real(dp) function temperature(model, spar, e)
  integer, intent(in) :: model
  real(dp), intent(in) :: spar(:)
  real(dp), intent(in) :: e          !< specific internal energy [cm^2/us^2]
  select case (model)
  case (code_strength_johnson_cook)
   temperature = spar(jc_t_room) + e/spar(jc_cv)
  case (code_strength_steinberg_guinan)
   temperature = spar(sg_t_room) + e/spar(sg_cv)
  case default
   temperature = 0.0_dp
  end select
 end function temperature

 !> Shear modulus mu [Mbar] of eq. 12 for model `model` at (rho, P, e) (0 without strength).
 pure real(dp) function shear_modulus(model, spar, rho, p, e)
  integer, intent(in) :: model
  real(dp), intent(in) :: spar(:)
  real(dp), intent(in) :: rho, p, e  !< density [g/cm^3], pressure [Mbar], energy [cm^2/us^2]
  select case (model)
  case (code_strength_epp)
   shear_modulus = epp_shear_modulus(spar)
  case (code_strength_johnson_cook)
   shear_modulus = jc_shear_modulus(spar)
  case (code_strength_steinberg_guinan)
   shear_modulus = sg_shear_modulus(spar, rho, p, temperature(model, spar, e))
  case (code_strength_bodner_partom)
   shear_modulus = bp_shear_modulus(spar)
  case default
   shear_modulus = 0.0_dp
  end select
 end function shear_modulus

 !> Yield stress Y [Mbar] of eq. 15 for model `model` at (rho, P, e, eps_p, rate) (0 without
 !! strength, and for Bodner-Partom, which has no yield surface).
 pure real(dp) function yield_stress(model, spar, rho, p, e, eps_p, rate)
  integer, intent(in) :: model
  real(dp), intent(in) :: spar(:)
  real(dp), intent(in) :: rho, p, e  !< density [g/cm^3], pressure [Mbar], energy [cm^2/us^2]
  real(dp), intent(in) :: eps_p      !< equivalent plastic strain
  real(dp), intent(in) :: rate       !< equivalent plastic strain rate [1/us]
  select case (model)
  case (code_strength_epp)
   yield_stress = epp_yield_stress(spar)
  case (code_strength_johnson_cook)
   yield_stress = jc_yield_stress(spar, eps_p, rate, temperature(model, spar, e), spar(jc_t_room))
  case (code_strength_steinberg_guinan)
   yield_stress = sg_yield_stress(spar, rho, p, temperature(model, spar, e), eps_p)
  case default
   yield_stress = 0.0_dp
  end select
 end function yield_stress

 !> dS/dt [Mbar/us] of n particles (eq. 12) from their velocity gradients; NaN for an unknown model.
 subroutine stress_rates(n, nmat, nspar, mat, str_id, spar, rho, p, e, s, gradv, dsdt)
  integer, intent(in) :: n, nmat, nspar
  integer, intent(in) :: mat(n)              !< 0-based material index of each particle
  integer, intent(in) :: str_id(nmat)
  real(dp), intent(in) :: spar(nspar, nmat)
  real(dp), intent(in) :: rho(n), p(n), e(n) !< density, pressure [Mbar], energy [cm^2/us^2]
  real(dp), intent(in) :: s(6,n)             !< deviatoric stress [Mbar], Voigt
  real(dp), intent(in) :: gradv(3,3,n)       !< L(a,b) = dv^a/dx^b [1/us]
  real(dp), intent(out) :: dsdt(6,n)
  integer :: i, k

  !$omp parallel do default(none) schedule(static) private(k) if(n >= min_parallel) &
  !$omp shared(dsdt, e, gradv, mat, n, p, rho, s, spar, str_id)
  do i = 1, n
   k = mat(i) + 1
   if (str_id(k) < 0 .or. str_id(k) > max_code_strength) then
    dsdt(:,i) = ieee_nan()
   else
    dsdt(:,i) = jaumann_rate(s(:,i), gradv(:,:,i), &
                               shear_modulus(str_id(k), spar(:,k), rho(i), p(i), e(i)))
   endif
  enddo
  !$omp end parallel do
 end subroutine stress_rates

 !> Longitudinal wave speed sqrt(cs^2 + 4 mu/(3 rho)) [cm/us] in place of the bulk sound speed cs.
 subroutine longitudinal_speed(n, nmat, nspar, mat, str_id, spar, rho, p, e, cs)
  integer, intent(in) :: n, nmat, nspar
  integer, intent(in) :: mat(n), str_id(nmat)
  real(dp), intent(in) :: spar(nspar, nmat), rho(n), p(n), e(n)
  real(dp), intent(inout) :: cs(n)
  integer :: i, k

  !$omp parallel do default(none) schedule(static) private(k) if(n >= min_parallel) &
  !$omp shared(cs, e, mat, n, p, rho, spar, str_id)
  do i = 1, n
   k = mat(i) + 1
   cs(i) = sqrt(cs(i)**2 + 4.0_dp*shear_modulus(str_id(k), spar(:,k), rho(i), p(i), e(i)) &
                 /(3.0_dp*rho(i)))
  enddo
  !$omp end parallel do
 end subroutine longitudinal_speed

 !> Hooke's law with the Jaumann terms (eq. 12), eps and R from L (eqs. 11, 14) [Mbar/us].
 pure function jaumann_rate(sv, gradv, mu) result(dsv)
  real(dp), intent(in) :: sv(6), gradv(3,3), mu
  real(dp) :: dsv(6)
  real(dp) :: s(3,3), eps(3,3), rot(3,3), ds(3,3), tr
  integer :: a

  s = full_tensor(sv)
  eps = 0.5_dp*(gradv + transpose(gradv))
  rot = 0.5_dp*(gradv - transpose(gradv))
  tr = eps(1,1) + eps(2,2) + eps(3,3)
  ! S^ag R^bg + S^gb R^ag = (S R^T + R S)^ab
  ds = 2.0_dp*mu*eps + matmul(s, transpose(rot)) + matmul(rot, s)
  do a = 1, 3
   ds(a,a) = ds(a,a) - 2.0_dp*mu*tr/3.0_dp
  enddo
  dsv = [ds(1,1), ds(2,2), ds(3,3), ds(1,2), ds(2,3), ds(1,3)]
 end function jaumann_rate

 !> Second invariant J = 1/2 S:S [Mbar^2] over all nine components (eq. 16).
 pure real(dp) function second_invariant(sv)
  real(dp), intent(in) :: sv(6)
  second_invariant = 0.5_dp*(sv(1)**2 + sv(2)**2 + sv(3)**2) + sv(4)**2 + sv(5)**2 + sv(6)**2
 end function second_invariant

 !> Von Mises radial return S <- f S, f = min(sqrt(Y0^2/(3 J)), 1) (eqs. 15-17).
 pure function von_mises_return(sv, y0) result(sr)
  real(dp), intent(in) :: sv(6)
  real(dp), intent(in) :: y0         !< yield stress [Mbar]
  real(dp) :: sr(6)
  real(dp) :: j3

  j3 = 3.0_dp*second_invariant(sv)
  if (j3 > y0*y0) then
   sr = sv*(y0/sqrt(j3))
  else
   sr = sv
  endif
 end function von_mises_return

 !> Radial return (eqs. 15-17) and its plastic strain d eps_p = (sqrt(3J) - Y)/(3 mu) >= 0.
 pure subroutine plastic_return(sv, y0, mu, sr, deps)
  real(dp), intent(in) :: sv(6)      !< trial deviator [Mbar]
  real(dp), intent(in) :: y0, mu     !< yield stress and shear modulus [Mbar]
  real(dp), intent(out) :: sr(6)     !< returned deviator [Mbar]
  real(dp), intent(out) :: deps      !< equivalent plastic strain increment (0 if mu = 0)
  real(dp) :: j3

  sr = von_mises_return(sv, y0)
  j3 = 3.0_dp*second_invariant(sv)
  deps = 0.0_dp
  if (j3 > y0*y0 .and. mu > 0.0_dp) deps = (sqrt(j3) - y0)/(3.0_dp*mu)
 end subroutine plastic_return

 !> Plastic correction of a trial deviator over a half kick h [us]: returned S, d eps_p, dW_p.
 pure subroutine plastic_update(model, spar, rho, p, e, eps_p, rate, w_p, sv, h, sr, deps, dwp)
  integer, intent(in) :: model
  real(dp), intent(in) :: spar(:)
  real(dp), intent(in) :: rho, p, e  !< density [g/cm^3], pressure [Mbar], energy [cm^2/us^2]
  real(dp), intent(in) :: eps_p      !< equivalent plastic strain (hardening of the yield)
  real(dp), intent(in) :: rate       !< equivalent plastic strain rate [1/us]
  real(dp), intent(in) :: w_p        !< plastic work per unit volume [Mbar]
  real(dp), intent(in) :: sv(6)      !< trial deviator (elastic predictor) [Mbar]
  real(dp), intent(in) :: h          !< time of the correction [us]
  real(dp), intent(out) :: sr(6)     !< corrected deviator [Mbar]
  real(dp), intent(out) :: deps      !< equivalent plastic strain increment (0 if mu = 0)
  real(dp), intent(out) :: dwp       !< plastic work increment per unit volume [Mbar] (0 if mu = 0)
  real(dp) :: mu, y0, qt, q

  mu = shear_modulus(model, spar, rho, p, e)
  qt = sqrt(3.0_dp*second_invariant(sv))
  if (model == code_strength_bodner_partom) then
   q = bp_relaxed_stress(spar, qt, mu, w_p, h)
   sr = sv
   if (q < qt) sr = sv*(q/qt)
   deps = 0.0_dp
   if (mu > 0.0_dp) deps = (qt - q)/(3.0_dp*mu)
  else
   y0 = yield_stress(model, spar, rho, p, e, eps_p, rate)
   call plastic_return(sv, y0, mu, sr, deps)
   q = min(qt, y0)
  endif
  ! q_trial^2 - q^2 = 3 mu deps (q_trial + q)
  dwp = 0.5_dp*deps*(3.0_dp*mu*deps + 2.0_dp*q)
 end subroutine plastic_update

 !> Viscoplastic state of a deviator: hardness Z [Mbar] and D_2^p [1/us^2] (0, 0 if rate-independent).
 pure subroutine viscoplastic_state(model, spar, sv, w_p, z, d2p)
  integer, intent(in) :: model
  real(dp), intent(in) :: spar(:)
  real(dp), intent(in) :: sv(6)      !< deviator [Mbar]
  real(dp), intent(in) :: w_p        !< plastic work per unit volume [Mbar]
  real(dp), intent(out) :: z, d2p
  select case (model)
  case (code_strength_bodner_partom)
   z = bp_hardness(spar, w_p)
   d2p = bp_rate_invariant(spar, second_invariant(sv), z)
  case default
   z = 0.0_dp
   d2p = 0.0_dp
  end select
 end subroutine viscoplastic_state

end module strength
