!> The damage package's part of a step: per particle before the pair pass (the load, the
!! active flaws, the rate of eq. 21, the coupling to pressure and deviator), the correction of
!! Hooke's law for a damaged shear modulus after it, and its own half kicks of D^(1/3).
!!
!! Coupling (the damage section's `coupling`, Wingate et al. 1997, "The Fracture Model"):
!!  - yield (the paper): the yield stress falls linearly to zero, Y (1 - D); applied in the half
!!    kicks as a radial return of S to that yield after the strength model's own correction
!!    (radial returns compose, so S is that of the return of the trial stress to (1 - D) Y; the
!!    relief is crack opening, not plastic strain or work); Bodner-Partom's hardness Z is its Y;
!!  - yield-shear: also the shear modulus of Hooke's law, 2 mu (1 - D) dev(eps_dot) (eq. 12);
!!  - deviator (Benz & Asphaug 1995): the pair sums see (1 - D) S and (1 - D) P for P < 0;
!!  - randles (Randles et al. 1995): 1 - D^2 on P < 0 and on the yield stress in tension.
!! The load is the maximum principal stress of the undamaged stress -P I + S, or, with
!! activation = strain, over the Young's modulus E = 9 K mu/(3 K + mu) with K = rho c_b^2.
!! Min-pressure: a particle with P < -p_min fails; its D jumps to 1 at the next half kick.
!! Half kicks: D^(1/3) += dt/2 rate, capped at (n_active/n_stored)^(1/3) and never lowered;
!! the running maximum n_active of the active flaws grows at the second kick.
module damage_step
 use sph_kinds, only: dp, i8, min_parallel
 use sph_codes, only: code_damage_min_pressure, code_damage_bonds, code_damage_none, mp_p_min, &
                      damage_activation_strain, damage_coupling_deviator, &
                      damage_coupling_yield_shear, code_strength_bodner_partom
 use sph_state, only: particle_state, run_controls, material_table
 use strength, only: shear_modulus, yield_stress, von_mises_return, viscoplastic_state
 use damage_point, only: max_principal, flaws_below, damage_growth, damage_top, &
                         tension_factor, yield_factor
 implicit none
 private
 public :: damage_state, damage_shear, damage_predict, damage_correct, damaged_pressure

contains

 !> Per particle (phase 3): sigma1, the flaws below the load, d(D^(1/3))/dt (eq. 21), the
 !! pressure of the pair sums and (deviator coupling, with strength) their deviator seff.
 subroutine damage_state(ps, ctl, mt, seff)
  type(particle_state), intent(inout) :: ps
  type(run_controls), intent(in) :: ctl
  type(material_table), intent(in) :: mt
  real(dp), allocatable, intent(out) :: seff(:,:)   !< (6, n) deviator of the sums, or (6, 1)
  real(dp) :: sv(6), load, mu, bulk, young, d
  integer :: i, k, model, nst, ns
  logical :: scaled

  ns = size(ps%s, 2)
  scaled = ctl%damage_coupling == damage_coupling_deviator .and. ns == ps%n
  allocate(seff(6, merge(ps%n, 1, scaled)))
  !$omp parallel do default(none) schedule(static) if(ps%n >= min_parallel) &
  !$omp private(sv, load, mu, bulk, young, d, k, model, nst) shared(ps, ctl, mt, seff, ns, scaled)
  !GCC$ novector
  do i = 1, ps%n
   k = ps%mat(i) + 1
   model = mt%damage_id(k)
   sv = 0.0_dp
   if (ns == ps%n) sv = ps%s(:,i)
   ps%sigma1(i) = max_principal(sv, ps%p(i))
   ps%n_load(i) = 0
   ps%dcbrtdt(i) = 0.0_dp
   nst = int(ps%flaws_start(i+1) - ps%flaws_start(i))
   if (model == code_damage_min_pressure) then
    if (ps%p(i) < -mt%damage_par(mp_p_min,k)) ps%n_load(i) = 1
   elseif (nst > 0) then
    load = ps%sigma1(i)
    if (ctl%damage_activation == damage_activation_strain) then
     mu = shear_modulus(mt%strength_id(k), mt%strength_par(:,k), ps%rho(i), ps%p(i), ps%e(i))
     bulk = ps%rho(i)*ps%cs(i)**2 - 4.0_dp*mu/3.0_dp     ! cs is longitudinal with strength
     young = 9.0_dp*bulk*mu/(3.0_dp*bulk + mu)
     load = 0.0_dp
     if (young > 0.0_dp) load = ps%sigma1(i)/young
    endif
    ps%n_load(i) = flaws_below(ps%flaws(ps%flaws_start(i)+1:ps%flaws_start(i+1)), load)
    ps%dcbrtdt(i) = damage_growth(ps%n_load(i), nst, ctl%damage_multiplier, ctl%damage_length, &
                                  ctl%crack_speed, ps%cs(i), ps%m(i)/ps%rho(i), ps%h(i), ctl%ndim)
   endif
   d = ps%dcbrt(i)**3
   if (scaled) seff(:,i) = (1.0_dp - d)*sv
   if (d > 0.0_dp) ps%p(i) = ps%p(i)*tension_factor(ctl%damage_coupling, d, ps%p(i))
  enddo
  !$omp end parallel do
 end subroutine damage_state

 !> The pressure the damaged material carries [Mbar]: the EOS pressure ps%p with the
 !! coupling's factor on tension (for output at the end of a stepping call).
 subroutine damaged_pressure(ps, ctl)
  type(particle_state), intent(inout) :: ps
  type(run_controls), intent(in) :: ctl
  real(dp) :: d
  integer :: i
  !$omp parallel do default(none) schedule(static) private(d) if(ps%n >= min_parallel) &
  !$omp shared(ps, ctl)
  do i = 1, ps%n
   d = ps%dcbrt(i)**3
   if (d > 0.0_dp) ps%p(i) = ps%p(i)*tension_factor(ctl%damage_coupling, d, ps%p(i))
  enddo
  !$omp end parallel do
 end subroutine damaged_pressure

 !> yield-shear coupling (phase 5): dS/dt -= D 2 mu dev(eps_dot), Hooke's law of eq. 12 with
 !! the shear modulus mu (1 - D) [Mbar/us].
 subroutine damage_shear(ps, mt, gradv)
  type(particle_state), intent(inout) :: ps
  type(material_table), intent(in) :: mt
  real(dp), intent(in) :: gradv(3,3,*)   !< velocity gradient dv^a/dx^b [1/us]
  real(dp) :: eps(3,3), tr, f
  integer :: i, k
  !$omp parallel do default(none) schedule(static) private(eps, tr, f, k) if(ps%n >= min_parallel) &
  !$omp shared(ps, mt, gradv)
  do i = 1, ps%n
   if (ps%dcbrt(i) <= 0.0_dp) cycle
   k = ps%mat(i) + 1
   eps = 0.5_dp*(gradv(:,:,i) + transpose(gradv(:,:,i)))
   tr = (eps(1,1) + eps(2,2) + eps(3,3))/3.0_dp
   f = 2.0_dp*ps%dcbrt(i)**3*shear_modulus(mt%strength_id(k), mt%strength_par(:,k), ps%rho(i), &
                                           ps%p(i), ps%e(i))
   ps%dsdt(:,i) = ps%dsdt(:,i) - f*[eps(1,1) - tr, eps(2,2) - tr, eps(3,3) - tr, eps(1,2), &
                                    eps(2,3), eps(1,3)]
  enddo
  !$omp end parallel do
 end subroutine damage_shear

 !> First half kick: D^(1/3) at the half step (hdc) and predicted, and S (half step and
 !! predicted) within the damaged yield stress of t^n.
 subroutine damage_predict(ps, ctl, mt, dt, hdc, shalf)
  type(particle_state), intent(inout) :: ps
  type(run_controls), intent(in) :: ctl
  type(material_table), intent(in) :: mt
  real(dp), intent(in) :: dt
  real(dp), intent(out) :: hdc(:)          !< D^(1/3) at the half step
  real(dp), intent(inout) :: shalf(:,:)    !< strength's S at the half step (6, ns)
  real(dp) :: top
  integer :: i
  logical :: cap_s
  cap_s = ctl%has_strength .and. ctl%damage_coupling /= damage_coupling_deviator
  !$omp parallel do default(none) schedule(static) private(top) if(ps%n >= min_parallel) &
  !$omp shared(ps, ctl, mt, dt, hdc, shalf, cap_s)
  do i = 1, ps%n
   if (cap_s) then
    call damaged_yield(ps, ctl, mt, i, ps%dcbrt(i), shalf(:,i))
    call damaged_yield(ps, ctl, mt, i, ps%dcbrt(i), ps%s(:,i))
   endif
   top = kick_top(ps, mt, i, ps%n_active(i))
   hdc(i) = grown(ps%dcbrt(i), 0.5_dp*dt*ps%dcbrtdt(i), top, mt%damage_id(ps%mat(i) + 1))
   ps%dcbrt(i) = grown(hdc(i), 0.5_dp*dt*ps%dcbrtdt(i), top, mt%damage_id(ps%mat(i) + 1))
  enddo
  !$omp end parallel do
 end subroutine damage_predict

 !> Second half kick: n_active, D^(1/3) at the end of the step, S within its damaged yield.
 subroutine damage_correct(ps, ctl, mt, dt, hdc)
  type(particle_state), intent(inout) :: ps
  type(run_controls), intent(in) :: ctl
  type(material_table), intent(in) :: mt
  real(dp), intent(in) :: dt
  real(dp), intent(in) :: hdc(:)
  real(dp) :: top
  integer :: i
  logical :: cap_s
  cap_s = ctl%has_strength .and. ctl%damage_coupling /= damage_coupling_deviator
  !$omp parallel do default(none) schedule(static) private(top) if(ps%n >= min_parallel) &
  !$omp shared(ps, ctl, mt, dt, hdc, cap_s)
  do i = 1, ps%n
   ps%n_active(i) = max(ps%n_active(i), ps%n_load(i))
   top = kick_top(ps, mt, i, ps%n_active(i))
   ps%dcbrt(i) = grown(hdc(i), 0.5_dp*dt*ps%dcbrtdt(i), top, mt%damage_id(ps%mat(i) + 1))
   if (cap_s) call damaged_yield(ps, ctl, mt, i, ps%dcbrt(i), ps%s(:,i))
  enddo
  !$omp end parallel do
 end subroutine damage_correct

 !> D^(1/3) after a half kick of increment inc: raised by inc up to its cap, never lowered;
 !! a min-pressure particle jumps to its cap (1 once it fails).
 pure real(dp) function grown(dcbrt, inc, top, model)
  real(dp), intent(in) :: dcbrt, inc, top
  integer, intent(in) :: model
  if (model == code_damage_min_pressure) then
   grown = max(dcbrt, top)
  else
   grown = max(dcbrt, min(dcbrt + inc, top))
  endif
 end function grown

 !> The cap of particle i's D^(1/3) in a half kick: 1 for a failed min-pressure particle (and
 !! one failing at the last evaluation), the flaws' cap otherwise.
 pure real(dp) function kick_top(ps, mt, i, n_active)
  type(particle_state), intent(in) :: ps
  type(material_table), intent(in) :: mt
  integer, intent(in) :: i, n_active
  integer :: model
  model = mt%damage_id(ps%mat(i) + 1)
  if (model == code_damage_min_pressure) then
   kick_top = 0.0_dp
   if (max(n_active, ps%n_load(i)) > 0) kick_top = 1.0_dp
  elseif (model == code_damage_none .or. model == code_damage_bonds) then
   kick_top = 0.0_dp
  else
   kick_top = damage_top(max(n_active, ps%n_load(i)), &
                         int(ps%flaws_start(i+1) - ps%flaws_start(i)))
  endif
 end function kick_top

 !> A deviator s of particle i returned radially to its damaged yield stress (1 - D) Y (or
 !! 1 - D^2 in tension, Randles); unchanged while D = 0.
 subroutine damaged_yield(ps, ctl, mt, i, dcbrt, s)
  type(particle_state), intent(in) :: ps
  type(run_controls), intent(in) :: ctl
  type(material_table), intent(in) :: mt
  integer, intent(in) :: i
  real(dp), intent(in) :: dcbrt
  real(dp), intent(inout) :: s(6)        !< deviator [Mbar]
  real(dp) :: f, y, z, d2p
  integer :: k
  if (dcbrt <= 0.0_dp) return
  f = yield_factor(ctl%damage_coupling, dcbrt**3, ps%p(i))
  if (f >= 1.0_dp) return
  k = ps%mat(i) + 1
  if (mt%strength_id(k) == code_strength_bodner_partom) then
   call viscoplastic_state(mt%strength_id(k), mt%strength_par(:,k), s, ps%w_p(i), z, d2p)
   y = z
  else
   y = yield_stress(mt%strength_id(k), mt%strength_par(:,k), ps%rho(i), ps%p(i), ps%e(i), &
                    ps%eps_p(i), ps%epsdot_p(i))
  endif
  s = von_mises_return(s, f*y)
 end subroutine damaged_yield

end module damage_step
