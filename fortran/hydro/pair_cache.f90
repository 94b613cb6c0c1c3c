!> What the pair passes read of a neighbour j, packed contiguously per particle (one cache line
!! and a half instead of ten scattered arrays): named rows of one array, and the tensors the
!! packages need.  The particle i side of a pair reads the same copies, so both sides use the
!! same bits.  Ghost particles (and later halo copies) are further columns, n+1 .. n+ng,
!! transformed copies of their sources' (bnd_ghosts).  The cache also carries the run's kernel
!! (pair_kernel), so that every force pass reads W_ij from the one choice.
module pair_cache
 use sph_kinds, only: dp, min_parallel
 use pair_kernel, only: pair_kernel_t
 use viscosity, only: balsara_factor
 use bnd_ghosts, only: ghost_list, ghost_columns, ghost_voigt_columns
 implicit none
 private
 public :: build_force_cache

 integer, parameter, public :: c_x = 1       !< rows c_x .. c_x+2: position [cm]
 integer, parameter, public :: c_v = 4       !< rows c_v .. c_v+2: velocity [cm/us]
 integer, parameter, public :: c_h = 7       !< smoothing length [cm]
 integer, parameter, public :: c_m = 8       !< mass [g]
 integer, parameter, public :: c_rho = 9     !< density [g/cm^3]
 integer, parameter, public :: c_prho2 = 10  !< P/rho^2 [cm^5/(g us^2)]
 integer, parameter, public :: c_cs = 11     !< sound (signal) speed [cm/us]
 integer, parameter, public :: c_fbal = 12   !< Balsara factor (1 without the switch)
 integer, parameter, public :: c_vol = 13    !< volume m/rho [cm^d]
 integer, parameter, public :: c_p = 14      !< pressure [Mbar]
 integer, parameter, public :: n_force_rows = 14

 !> The neighbour data of the force pass.
 type, public :: force_cache
  type(pair_kernel_t) :: kern           !< the run's kernel
  real(dp), allocatable :: hot(:,:)     !< (n_force_rows, j)
  real(dp), allocatable :: s(:,:)       !< S_j [Mbar], Voigt (6, j), with strength
  real(dp), allocatable :: srho2(:,:)   !< S_j/rho_j^2 (6, j), with strength
  real(dp), allocatable :: rart(:,:)    !< artificial stress R_j (6, j) [cm^5/(g us^2)]
  real(dp), allocatable :: spacing(:)   !< (m_j/rho_j)^(1/d) [cm], with the artificial stress
  real(dp), allocatable :: w(:)         !< ring weight w_j, in a curvilinear geometry (geom_hoop)
 end type force_cache

contains

 !> The force pass's neighbour data of n particles (strength: ns = n; art: nr = n; ring
 !! weights w of a curvilinear geometry: nw = n, and the masses m are then m / w).
 subroutine build_force_cache(kc, n, ndim, ns, nr, nw, balsara, with_p, x, v, h, m, w, rho, p, &
                              cs, divv, curlv, s, rart, gl, cache)
  type(pair_kernel_t), intent(in) :: kc   !< the run's kernel
  integer, intent(in) :: n, ndim, ns, nr, nw
  logical, intent(in) :: balsara
  logical, intent(in) :: with_p          !< keep the row c_p (the passes that read P itself)
  real(dp), intent(in) :: x(3,n), v(3,n), h(n), m(n), w(nw), rho(n), p(n), cs(n), divv(n), &
                          curlv(n)
  real(dp), intent(in) :: s(6,ns)
  !> artificial stress R_i [cm^5/(g us^2)] (6, nr); without ghosts the cache takes it over
  !! (rart is then unallocated on return), which saves a copy of 48 B per particle
  real(dp), allocatable, intent(inout) :: rart(:,:)
  type(ghost_list), intent(in) :: gl      !< ghosts: columns n+1 .. n+gl%n
  type(force_cache), intent(out) :: cache
  integer :: i, nt

  nt = n + gl%n
  cache%kern = kc
  allocate(cache%hot(merge(n_force_rows, c_p - 1, with_p),nt))   ! c_p is the last row
  if (ns == n) allocate(cache%s(6,nt), cache%srho2(6,nt))
  if (nr == n) then
   if (gl%n == 0) then
    call move_alloc(rart, cache%rart)
   else
    allocate(cache%rart(6,nt))
    cache%rart(:,1:n) = rart
   endif
   allocate(cache%spacing(nt))
   cache%spacing(1:n) = (m/rho)**(1.0_dp/ndim)
  endif
  if (nw == n) then
   allocate(cache%w(nt))
   cache%w(1:n) = w
   if (gl%n > 0) cache%w(n+1:nt) = w(gl%src)
  endif
  !$omp parallel do default(none) schedule(static) if(n >= min_parallel) &
  !$omp shared(n, ns, balsara, with_p, x, v, h, m, rho, p, cs, divv, curlv, s, cache)
  do i = 1, n
   cache%hot(c_x:c_x+2,i) = x(:,i)
   cache%hot(c_v:c_v+2,i) = v(:,i)
   cache%hot(c_h,i) = h(i)
   cache%hot(c_m,i) = m(i)
   cache%hot(c_rho,i) = rho(i)
   cache%hot(c_prho2,i) = p(i)/(rho(i)*rho(i))
   cache%hot(c_cs,i) = cs(i)
   cache%hot(c_fbal,i) = balsara_factor(balsara, divv(i), curlv(i), cs(i), h(i))
   cache%hot(c_vol,i) = m(i)/rho(i)
   if (with_p) cache%hot(c_p,i) = p(i)
   if (ns == n) then
    cache%s(:,i) = s(:,i)
    cache%srho2(:,i) = s(:,i)/(rho(i)*rho(i))
   endif
  enddo
  !$omp end parallel do
  if (gl%n == 0) return
  call ghost_columns(gl, n, cache%hot, [c_x], [c_v])
  if (ns == n) then
   call ghost_voigt_columns(gl, n, cache%s)
   call ghost_voigt_columns(gl, n, cache%srho2)
  endif
  if (nr == n) then
   call ghost_voigt_columns(gl, n, cache%rart)
   cache%spacing(n+1:nt) = cache%spacing(gl%src)
  endif
 end subroutine build_force_cache

end module pair_cache
