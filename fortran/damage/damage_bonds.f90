!> Bond breaking (Wingate et al. 1997, "New Directions in Fracture Work"): "a bond between two
!! particles is broken if the particles are in tension and if their maximum principal stress
!! exceeds some user-specified value".  Read here as: the pair is in tension when its pressure
!! sum p_i + p_j is negative (the paper's separation test), and its stress is the mean
!! sigma_ij = (sigma_i + sigma_j)/2 of sigma = -P I + S; the bond breaks when the largest
!! eigenvalue of sigma_ij (bond_criterion principal) or its normal component along the bond
!! (normal) exceeds the smaller bond strength of the two particles.  A broken bond stays
!! broken (restarts keep it); the pair leaves every sum from then on (damage_pairs).
!! A gather pass over each particle's neighbours in the support, writing only its own bond
!! entries; the criterion is symmetric in i and j to the bit, so both ends break together.
module damage_bonds
 use sph_kinds, only: dp, i8, min_parallel
 use sph_codes, only: bond_criterion_normal
 use pair_kernel, only: pair_h
 use pair_cache, only: force_cache, c_x, c_h, c_p
 use damage_pairs, only: pair_rule, bond_entry
 use damage_point, only: max_principal, normal_stress
 implicit none
 private
 public :: break_bonds

contains

 !> Mark the bonds of n particles that break at the stresses of the force cache.
 subroutine break_bonds(n, criterion, strength, cache, nstart, nlist, rule)
  integer, intent(in) :: n
  integer, intent(in) :: criterion         !< bond_criterion_principal or _normal
  logical, intent(in) :: strength          !< cache%s holds the deviators
  type(force_cache), intent(in) :: cache
  integer(i8), intent(in) :: nstart(n+1)
  integer, intent(in) :: nlist(*)
  type(pair_rule), intent(in) :: rule      !< its bond entries (the state's) are updated
  real(dp) :: dx(3), sv(6), r2, hij, psum, load
  integer(i8) :: k, at
  integer :: i, j

  !$omp parallel do default(none) schedule(static) if(n >= min_parallel) &
  !$omp private(dx, sv, r2, hij, psum, load, k, at, j) &
  !$omp shared(n, criterion, strength, cache, nstart, nlist, rule)
  do i = 1, n
   if (rule%bstart(i+1) == rule%bstart(i)) cycle
   do k = nstart(i), nstart(i+1) - 1
    j = nlist(k)
    dx = cache%hot(c_x:c_x+2,i) - cache%hot(c_x:c_x+2,j)
    r2 = dx(1)*dx(1) + dx(2)*dx(2) + dx(3)*dx(3)
    hij = pair_h(cache%hot(c_h,i), cache%hot(c_h,j))
    if (r2 >= 4.0_dp*hij*hij .or. r2 <= 0.0_dp) cycle
    psum = cache%hot(c_p,i) + cache%hot(c_p,j)
    if (psum >= 0.0_dp) cycle
    at = bond_entry(rule, i, rule%key(j))
    if (at == 0) cycle
    if (mod(rule%bond(at), 2_i8) == 1) cycle
    sv = 0.0_dp
    if (strength) sv = 0.5_dp*(cache%s(:,i) + cache%s(:,j))
    if (criterion == bond_criterion_normal) then
     load = normal_stress(sv, 0.5_dp*psum, dx/sqrt(r2))
    else
     load = max_principal(sv, 0.5_dp*psum)
    endif
    if (load > min(rule%sbond(i), rule%sbond(j))) rule%bond(at) = rule%bond(at) + 1
   enddo
  enddo
  !$omp end parallel do
 end subroutine break_bonds

end module damage_bonds
