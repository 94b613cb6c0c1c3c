!> Second pair pass of the stress-difference method (Monaghan & Morris 1993, Randles &
!! Libersky 1996; paper eq. 32 and the section "Stress Difference Method").
!!
!! The stress enters through its difference and the renormalised gradient B_i grad_i W_ij
!! (B_i from pass 1, sph_renormalise),
!!   dv_i/dt = (1/rho_i) [ sum_j V_j (sigma_j - sigma_i) . B_i grad_i W_ij
!!                         + w_i sigma_i . B_i D_i ] - sum_j m_j Pi_ij grad_i W_ij,
!!   de_i/dt = (1/rho_i) sigma_i : L_i + (1/2) sum_j m_j Pi_ij v_ij . grad_i W_ij,
!! with V_j = m_j/rho_j and L_i the renormalised velocity gradient of pass 1
!! (sigma_i : L_i = -P_i div v_i + S_i : L_i).  This is eq. 32 for uniform density (where
!! m_j/rho_j^2 = V_j/rho_i), with the sign of grad_i W; its weights V_j/rho_i keep
!! (1/rho) div sigma exact for linear stress fields at any density.  The difference sum alone
!! exerts no force from a uniform stress, free surfaces included, so it never imposes
!! sigma . n = 0 there.  The free-surface term does: the missing part of a surface particle's
!! kernel is filled with zero-stress ghosts, whose share of the difference sum is
!! -sigma_i . sum_ghosts V grad W = sigma_i . D_i, D_i = sum_j V_j grad_i W_ij (the kernel
!! deficit; zero in a complete kernel), renormalised like the rest (B_i: in 1D at h = dx the
!! end particle then feels exactly the traction of its neighbour, as a finite-volume end cell
!! would).  Its weight w_i = surface_weight(h_i |B_i D_i|) (sph_renormalise) is exactly 0 where
!! the deficit is below 0.4/h (the interior, also of +-20% jittered lattices), so interior
!! rates keep their exactness for linear fields, and no sigma_i D_i term (the standard-SPH
!! tensile-instability term) acts there; it is 1 on the outer layer of a free surface
!! (deficit 0.67 .. 1.2/h).  Other bodies' particles are neighbours like any: a closed contact
!! is not a free surface.  The energy equation is unchanged: the ghost force does work that no
!! internal energy balances (measured in tests/validation/test_release.py).  The stress part
!! is not antisymmetric in i and j, so momentum and energy are conserved only to the accuracy
!! of the gradients (measured in the tests); the viscosity keeps its symmetric, conservative
!! form.  With the artificial stress its pair terms are added as in pass2_sph.
module pass2_stress_difference
 use sph_kinds, only: dp, i8, min_parallel, pair_chunk
 use kernel_cubic, only: kernel_norm
 use pair_kernel, only: pair_h, pair_gradient
 use pair_cache, only: force_cache, c_x, c_v, c_h, c_m, c_rho, c_cs, c_fbal, c_vol, c_p
 use viscosity, only: viscosity_params, pair_viscosity
 use sph_artificial_stress, only: pair_factor, art_pair_terms
 use sph_renormalise, only: surface_weight
 use damage_pairs, only: pair_rule, pair_cut
 use utils_tensor, only: voigt_dot, voigt_contract
 implicit none
 private
 public :: forces_stress_difference

contains

 !> a [cm/us^2], de/dt [cm^2/us^3] and signal speeds of n particles (eq. 32 + free surface).
 subroutine forces_stress_difference(n, ndim, strength, art, nexp, visc, cache, nstart, nlist, &
                                     bmat, divv, gradv, a, dedt, vsig, rule)
  integer, intent(in) :: n, ndim
  logical, intent(in) :: strength, art   !< deviatoric stress; artificial stress
  integer, intent(in) :: nexp            !< exponent n of f_ij^n
  type(viscosity_params), intent(in) :: visc
  type(force_cache), intent(in) :: cache
  integer(i8), intent(in) :: nstart(n+1)
  integer, intent(in) :: nlist(*)
  real(dp), intent(in) :: bmat(3,3,n)    !< correction matrices B_i [1] (pass 1)
  real(dp), intent(in) :: divv(n)        !< renormalised div v [1/us] (pass 1)
  real(dp), intent(in) :: gradv(3,3,*)   !< renormalised dv^a/dx^b [1/us] (pass 1, strength)
  real(dp), intent(out) :: a(3,n), dedt(n), vsig(n)
  type(pair_rule), intent(in) :: rule    !< pairs cut by damage or broken bonds
  real(dp) :: sigma, dx(3), dv(3), gw(3), gb(3), tg(3), asd(3), dsum(3), bi(3,3), rij(6), &
              ri(6), si(6), sj(6), sgs(6), r2, rinv, hij, hinv, hd, vdotx, muabs, pij, ai(3), &
              dei, mumax, mj, fij, pi_, rhoi, vj
  integer(i8) :: k
  integer :: i, j

  sigma = kernel_norm(ndim)
  !$omp parallel do default(none) schedule(dynamic, pair_chunk) if(n >= min_parallel) &
  !$omp shared(n, ndim, strength, art, nexp, visc, cache, nstart, nlist, bmat, divv, gradv) &
  !$omp shared(sigma, a, dedt, vsig, rule) &
  !$omp private(j, k, dx, dv, gw, gb, tg, asd, dsum, bi, rij, sgs, r2, rinv, hij, hinv, hd) &
  !$omp private(vdotx, muabs, pij, ai, dei, mumax, mj, fij, pi_, rhoi, vj, ri, si, sj)
  do i = 1, n
   pi_ = cache%hot(c_p,i)
   rhoi = cache%hot(c_rho,i)
   ai = 0.0_dp
   asd = 0.0_dp
   dsum = 0.0_dp
   bi = bmat(:,:,i)
   if (art) ri = cache%rart(:,i)
   if (strength) si = cache%s(:,i)
   dei = 0.0_dp
   mumax = 0.0_dp
   do k = nstart(i), nstart(i+1) - 1
    j = nlist(k)
    dx = cache%hot(c_x:c_x+2,i) - cache%hot(c_x:c_x+2,j)
    r2 = dx(1)*dx(1) + dx(2)*dx(2) + dx(3)*dx(3)
    hij = pair_h(cache%hot(c_h,i), cache%hot(c_h,j))
    if (r2 >= 4.0_dp*hij*hij) cycle
    if (rule%active) then
     if (pair_cut(rule, i, j, cache%hot(c_p,i) + cache%hot(c_p,j))) cycle
    endif
    if (r2 <= 0.0_dp) cycle
    call pair_gradient(dx, r2, hij, sigma, ndim, hinv, rinv, hd, gw)
    dv = cache%hot(c_v:c_v+2,i) - cache%hot(c_v:c_v+2,j)
    vdotx = dv(1)*dx(1) + dv(2)*dx(2) + dv(3)*dx(3)
    mj = cache%hot(c_m,j)
    call pair_viscosity(visc, vdotx, r2, hij, cache%hot(c_cs,i), cache%hot(c_cs,j), &
                        cache%hot(c_fbal,i), cache%hot(c_fbal,j), rhoi, cache%hot(c_rho,j), &
                        pij, muabs)
    mumax = max(mumax, muabs)
    if (art) call art_pair_terms(mj*pair_factor(cache%spacing(i), cache%spacing(j), &
                                                r2*rinv*hinv, hinv, nexp), &
                                 ri, cache%rart(:,j), gw, dv, ai, dei)
    vj = cache%hot(c_vol,j)
    gb = bi(:,1)*gw(1) + bi(:,2)*gw(2) + bi(:,3)*gw(3)
    asd = asd - (vj*(cache%hot(c_p,j) - pi_))*gb
    dsum = dsum + vj*gw
    if (strength) then
     sj = cache%s(:,j)
     asd = asd + vj*voigt_dot(sj - si, gb)
    endif
    ai = ai - mj*pij*gw
    dei = dei + mj*0.5_dp*pij*(dv(1)*gw(1) + dv(2)*gw(2) + dv(3)*gw(3))
   enddo
   dei = dei - pi_*divv(i)/rhoi
   if (strength) dei = dei + voigt_contract(si, gradv(:,:,i))/rhoi
   ! Free surface: the missing part of the kernel as zero-stress ghosts, sigma_i . B_i D_i.
   gb = bi(:,1)*dsum(1) + bi(:,2)*dsum(2) + bi(:,3)*dsum(3)
   fij = surface_weight(cache%hot(c_h,i)*sqrt(gb(1)*gb(1) + gb(2)*gb(2) + gb(3)*gb(3)))
   if (fij > 0.0_dp) then
    sgs = 0.0_dp
    if (strength) sgs = si
    sgs(1:3) = sgs(1:3) - pi_
    asd = asd + fij*voigt_dot(sgs, gb)
   endif
   ai = ai + asd/rhoi
   a(:,i) = ai
   dedt(i) = dei
   vsig(i) = cache%hot(c_cs,i) + 1.2_dp*(visc%alpha*cache%hot(c_cs,i) + visc%beta*mumax)
  enddo
  !$omp end parallel do
 end subroutine forces_stress_difference

end module pass2_stress_difference
