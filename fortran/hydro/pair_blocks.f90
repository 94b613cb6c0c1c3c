!> A particle's neighbours in blocks of packed pairs, as the force passes walk them: of up to
!! `block` entries of the list, the pairs inside the support (less those the pair rule cuts,
!! and the particle's own image at r = 0) are packed into short contiguous arrays with their
!! kernel gradient (pair_kernel), v_ij and viscosity (viscosity), formed in loops without
!! branches that the compiler vectorises, by the same operations as one pair at a time: the
!! same bits.  MLS keeps the coincident pairs (r = 0, 1/r taken as 0 as pair_gradient does):
!! their grad W_ij vanishes but W_ij does not.
module pair_blocks
 use sph_kinds, only: dp, i8
 use pair_kernel, only: pair_h, pair_inside, shape_values
 use kernel_cubic, only: h_power
 use pair_cache, only: force_cache, c_x, c_v, c_h, c_m, c_rho, c_cs, c_fbal, c_p
 use viscosity, only: viscosity_params, pair_viscosity
 use damage_pairs, only: pair_rule, pair_cut
 implicit none
 private
 public :: pack_pairs

 integer, parameter, public :: block = 64    !< neighbour-list entries per block of packed pairs

 !> The packed pairs (i, j_k), k = 1 .. m, of a block of i's neighbour list.
 type, public :: pair_block
  integer :: m = 0                      !< pairs packed
  integer :: j(block)                   !< neighbour j
  real(dp) :: dx(block,3)               !< x_ij [cm]
  real(dp) :: r2(block)                 !< r_ij^2 [cm^2]
  real(dp) :: hij(block)                !< h_ij [cm]
  real(dp) :: hinv(block)               !< 1/h_ij [1/cm]
  real(dp) :: rinv(block)               !< 1/r_ij [1/cm]
  real(dp) :: q(block)                  !< r_ij/h_ij [1]
  real(dp) :: gw(block,3)               !< grad_i W_ij [cm^-(d+1)]
  real(dp) :: dv(block,3)               !< v_ij [cm/us]
  real(dp) :: mj(block)                 !< m_j [g]
  real(dp) :: pij(block)                !< Pi_ij [cm^5/(g us^2)]
  real(dp) :: muabs(block)              !< |mu_ij| [cm/us]
 end type pair_block

contains

 !> The pairs of particle i's list entries kb .. ke (at most `block`) packed into pb, with
 !! grad_i W_ij (pair_kernel's pair_gradient), v_ij and Pi_ij; nn counts the pairs inside the
 !! support that the rule keeps (r = 0 included); with coincident, the pairs at r = 0 are
 !! packed too.
 subroutine pack_pairs(cache, visc, rule, ndim, i, kb, ke, nlist, pb, nn, coincident)
  type(force_cache), intent(in) :: cache
  type(viscosity_params), intent(in) :: visc
  type(pair_rule), intent(in) :: rule
  integer, intent(in) :: ndim, i
  integer(i8), intent(in) :: kb, ke
  integer, intent(in) :: nlist(*)
  type(pair_block), intent(inout) :: pb
  integer, intent(inout) :: nn
  logical, intent(in), optional :: coincident   !< also pack the pairs at r = 0 (MLS)
  real(dp) :: xi(3), vi(3), hi, hd(block), df(block), vdotx
  logical :: inside(block), keep0
  integer :: k, m, nb, j, c

  keep0 = .false.
  if (present(coincident)) keep0 = coincident
  xi = cache%hot(c_x:c_x+2,i)
  vi = cache%hot(c_v:c_v+2,i)
  hi = cache%hot(c_h,i)
  nb = int(ke - kb) + 1
  ! the candidates: x_ij, r^2, h_ij and whether the pair is inside the support
  do k = 1, nb
   j = nlist(kb + k - 1)
   pb%j(k) = j
   pb%dx(k,1) = xi(1) - cache%hot(c_x,j)
   pb%dx(k,2) = xi(2) - cache%hot(c_x+1,j)
   pb%dx(k,3) = xi(3) - cache%hot(c_x+2,j)
   pb%r2(k) = pb%dx(k,1)*pb%dx(k,1) + pb%dx(k,2)*pb%dx(k,2) + pb%dx(k,3)*pb%dx(k,3)
   pb%hij(k) = pair_h(hi, cache%hot(c_h,j))
   inside(k) = pair_inside(cache%kern, pb%r2(k), pb%hij(k))
  enddo
  if (rule%active) then
   do k = 1, nb
    if (inside(k)) inside(k) = .not. pair_cut(rule, i, pb%j(k), cache%hot(c_p,i) + &
                                              cache%hot(c_p,pb%j(k)))
   enddo
  endif
  ! packed in place: the pairs inside the support at a distance r > 0 (or any, keep0)
  m = 0
  do k = 1, nb
   nn = nn + merge(1, 0, inside(k))
   pb%j(m+1) = pb%j(k)
   pb%dx(m+1,:) = pb%dx(k,:)
   pb%r2(m+1) = pb%r2(k)
   pb%hij(m+1) = pb%hij(k)
   m = m + merge(1, 0, inside(k) .and. (keep0 .or. pb%r2(k) > 0.0_dp))
  enddo
  pb%m = m
  if (m == 0) return
  ! the kernel gradient, one dispatch on the kernel for the block
  do k = 1, m
   pb%hinv(k) = 1.0_dp/pb%hij(k)
   pb%rinv(k) = 1.0_dp/sqrt(pb%r2(k))
  enddo
  if (keep0) pb%rinv(1:m) = merge(pb%rinv(1:m), 0.0_dp, pb%r2(1:m) > 0.0_dp)
  do k = 1, m
   hd(k) = cache%kern%sigma*h_power(pb%hinv(k), ndim)
   pb%q(k) = pb%r2(k)*pb%rinv(k)*pb%hinv(k)
  enddo
  call shape_values(cache%kern, m, pb%q, .true., df)
  do c = 1, 3
   do k = 1, m
    pb%gw(k,c) = pb%dx(k,c)*(hd(k)*pb%hinv(k)*df(k)*pb%rinv(k))
   enddo
  enddo
  ! v_ij and the viscosity
  do k = 1, m
   j = pb%j(k)
   pb%dv(k,1) = vi(1) - cache%hot(c_v,j)
   pb%dv(k,2) = vi(2) - cache%hot(c_v+1,j)
   pb%dv(k,3) = vi(3) - cache%hot(c_v+2,j)
   vdotx = pb%dv(k,1)*pb%dx(k,1) + pb%dv(k,2)*pb%dx(k,2) + pb%dv(k,3)*pb%dx(k,3)
   pb%mj(k) = cache%hot(c_m,j)
   call pair_viscosity(visc, vdotx, pb%r2(k), pb%hij(k), cache%hot(c_cs,i), cache%hot(c_cs,j), &
                       cache%hot(c_fbal,i), cache%hot(c_fbal,j), cache%hot(c_rho,i), &
                       cache%hot(c_rho,j), pb%pij(k), pb%muabs(k))
  enddo
 end subroutine pack_pairs

end module pair_blocks
