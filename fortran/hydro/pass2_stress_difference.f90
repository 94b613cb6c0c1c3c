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
!! form.  With the artificial stress its pair terms are added as in pass2_sph.  The pairs are
!! walked in blocks of packed pairs (pair_blocks), as in pass2_sph.
module pass2_stress_difference
 use sph_kinds, only: dp, i8, min_parallel, pair_chunk
 use pair_cache, only: force_cache, c_h, c_cs, c_vol, c_p, c_rho
 use pair_blocks, only: pair_block, block, pack_pairs
 use viscosity, only: viscosity_params
 use sph_artificial_stress, only: art_block_terms
 use sph_renormalise, only: surface_weight
 use damage_pairs, only: pair_rule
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
  type(pair_block) :: pb
  real(dp) :: rr(block), fij(block), da_art(block,3), de_art(block), gb(block,3), &
              da_p(block,3), da_s(block,3), dsv(block,3), de_v(block)
  real(dp) :: asd(3), dsum(3), bi(3,3), si(6), sj(6), sgs(6), g(3), ai(3), dei, mumax, fs, &
              pi_, rhoi, vj
  integer(i8) :: kb
  integer :: i, k, m, nn

  rr = 1.0_dp
  !$omp parallel do default(none) schedule(dynamic, pair_chunk) if(n >= min_parallel) &
  !$omp shared(n, ndim, strength, art, nexp, visc, cache, nstart, nlist, bmat, divv, gradv) &
  !$omp shared(a, dedt, vsig, rule, rr) &
  !$omp private(pb, fij, da_art, de_art, gb, da_p, da_s, dsv, de_v, asd, dsum, bi, si, sj) &
  !$omp private(sgs, g, ai, dei, mumax, fs, pi_, rhoi, vj, kb, k, m, nn)
  do i = 1, n
   pi_ = cache%hot(c_p,i)
   rhoi = cache%hot(c_rho,i)
   ai = 0.0_dp
   asd = 0.0_dp
   dsum = 0.0_dp
   bi = bmat(:,:,i)
   si = 0.0_dp
   if (strength) si = cache%s(:,i)
   dei = 0.0_dp
   mumax = 0.0_dp
   nn = 0
   do kb = nstart(i), nstart(i+1) - 1, block
    call pack_pairs(cache, visc, rule, ndim, i, kb, min(kb + block - 1, nstart(i+1) - 1), nlist, &
                    pb, nn)
    m = pb%m
    if (m == 0) cycle
    if (art) call art_block_terms(cache, i, pb, rr, rr, nexp, fij, da_art, de_art)
    ! the stress difference through B_i grad_i W_ij, the kernel deficit, the viscosity
    do k = 1, m
     vj = cache%hot(c_vol,pb%j(k))
     gb(k,:) = bi(:,1)*pb%gw(k,1) + bi(:,2)*pb%gw(k,2) + bi(:,3)*pb%gw(k,3)
     da_p(k,:) = (vj*(cache%hot(c_p,pb%j(k)) - pi_))*gb(k,:)
     dsv(k,:) = vj*pb%gw(k,:)
     de_v(k) = pb%mj(k)*0.5_dp*pb%pij(k)*(pb%dv(k,1)*pb%gw(k,1) + pb%dv(k,2)*pb%gw(k,2) + &
                                          pb%dv(k,3)*pb%gw(k,3))
    enddo
    if (strength) then
     do k = 1, m
      sj = cache%s(:,pb%j(k)) - si
      g = gb(k,:)
      da_s(k,:) = cache%hot(c_vol,pb%j(k))*voigt_dot(sj, g)
     enddo
    endif
    ! the sums, in list order
    do k = 1, m
     mumax = max(mumax, pb%muabs(k))
    enddo
    do k = 1, m
     if (art) then
      ai = ai + da_art(k,:)
      dei = dei - de_art(k)
     endif
     asd = asd - da_p(k,:)
     dsum = dsum + dsv(k,:)
     if (strength) asd = asd + da_s(k,:)
     ai = ai - pb%mj(k)*pb%pij(k)*pb%gw(k,:)
     dei = dei + de_v(k)
    enddo
   enddo
   dei = dei - pi_*divv(i)/rhoi
   if (strength) dei = dei + voigt_contract(si, gradv(:,:,i))/rhoi
   ! Free surface: the missing part of the kernel as zero-stress ghosts, sigma_i . B_i D_i.
   g = bi(:,1)*dsum(1) + bi(:,2)*dsum(2) + bi(:,3)*dsum(3)
   fs = surface_weight(cache%hot(c_h,i)*sqrt(g(1)*g(1) + g(2)*g(2) + g(3)*g(3)))
   if (fs > 0.0_dp) then
    sgs = 0.0_dp
    if (strength) sgs = si
    sgs(1:3) = sgs(1:3) - pi_
    asd = asd + fs*voigt_dot(sgs, g)
   endif
   ai = ai + asd/rhoi
   a(:,i) = ai
   dedt(i) = dei
   vsig(i) = cache%hot(c_cs,i) + 1.2_dp*(visc%alpha*cache%hot(c_cs,i) + visc%beta*mumax)
  enddo
  !$omp end parallel do
 end subroutine forces_stress_difference

end module pass2_stress_difference
