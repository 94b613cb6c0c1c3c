!> Ghost particles: transformed copies of the particles near a boundary plane, which the pair
!! passes see as neighbours (columns n+1 .. n+ng of their neighbour data) but never step.
!!
!! A ghost k is its source particle src(k) seen through an affine map x' = S x + o with a
!! diagonal S of signs: a reflecting (symmetry) plane x_a = c gives S_aa = -1, o_a = 2c; a
!! periodic pair of planes would give S = I, o_a = +-L.  Vectors transform with S (v' = S v),
!! symmetric tensors as S T S (Voigt component ab gets S_aa S_bb), scalars are copied; this is
!! how each field declares it transforms (sphinxpy/physics/registry.py, Field.transform).
!! Planes are applied in turn, the later ones to the ghosts of the earlier ones as well, so
!! two reflecting planes that meet make the corner image too.
!!
!! The ghost list is made when the neighbour list is built, from the reference positions and
!! smoothing lengths (x0, h0) of that build: a particle j is a source when its distance to the
!! plane is below f (h0_j + max h0), the farthest any ghost of it can be from a neighbour i
!! (|x_i - x'_j| >= d_i + d_j), f = 1 + skin the list's reach.  The ghosts move with their
!! sources, so the list stays valid exactly as long as the neighbour list does.
!! Planes (the controls' `planes`): per plane a kind (0 none, 1 reflect), an axis (1, 2, 3) and
!! a position [cm].
module bnd_ghosts
 use sph_kinds, only: dp
 implicit none
 private
 public :: make_ghosts, ghost_positions, ghost_columns, ghost_voigt_columns, ghost_int_columns

 integer, parameter, public :: max_planes = 6
 integer, parameter, public :: plane_none = 0, plane_reflect = 1

 !> The ghosts of one neighbour-list build.
 type, public :: ghost_list
  integer :: n = 0                        !< number of ghosts
  integer, allocatable :: src(:)          !< source particle of each ghost (1 .. n owned)
  real(dp), allocatable :: sgn(:,:)       !< (3, n) diagonal of S
  real(dp), allocatable :: off(:,:)       !< (3, n) offset o [cm]
 end type ghost_list

contains

 !> The ghosts of n particles at reference positions x0 [cm] with h0 [cm], for reach f (h_i + h_j).
 subroutine make_ghosts(planes, n, x0, h0, f, gl)
  real(dp), intent(in) :: planes(3, max_planes)
  integer, intent(in) :: n
  real(dp), intent(in) :: x0(3,n), h0(n), f
  type(ghost_list), intent(inout) :: gl
  integer, allocatable :: src(:)
  real(dp), allocatable :: sgn(:,:), off(:,:), pos(:,:), h(:)
  real(dp) :: hmax, c
  integer :: p, a, k, m, total

  gl%n = 0
  if (allocated(gl%src)) deallocate(gl%src, gl%sgn, gl%off)
  if (n == 0 .or. all(nint(planes(1,:)) == plane_none)) return
  hmax = maxval(h0)
  ! the images so far: the particles themselves (identity), then the ghosts of each plane
  allocate(src(n), sgn(3,n), off(3,n), pos(3,n), h(n))
  do k = 1, n
   src(k) = k
  enddo
  sgn = 1.0_dp
  off = 0.0_dp
  pos = x0
  h = h0
  total = n
  do p = 1, max_planes
   if (nint(planes(1,p)) /= plane_reflect) cycle
   a = nint(planes(2,p))
   c = planes(3,p)
   m = count(abs(pos(a,1:total) - c) < f*(h(1:total) + hmax))
   call grow(m)
   m = total
   do k = 1, m
    if (abs(pos(a,k) - c) >= f*(h(k) + hmax)) cycle
    total = total + 1
    src(total) = src(k)
    sgn(:,total) = sgn(:,k)
    off(:,total) = off(:,k)
    sgn(a,total) = -sgn(a,k)
    off(a,total) = 2.0_dp*c - off(a,k)
    pos(:,total) = pos(:,k)
    pos(a,total) = 2.0_dp*c - pos(a,k)
    h(total) = h(k)
   enddo
  enddo
  gl%n = total - n
  allocate(gl%src(gl%n), gl%sgn(3,gl%n), gl%off(3,gl%n))
  gl%src = src(n+1:total)
  gl%sgn = sgn(:,n+1:total)
  gl%off = off(:,n+1:total)

 contains

  !> Room for m more images.
  subroutine grow(m)
   integer, intent(in) :: m
   integer, allocatable :: isrc(:)
   real(dp), allocatable :: t3(:,:), t1(:)
   if (total + m <= size(src)) return
   allocate(isrc(total + m))
   isrc(1:total) = src(1:total)
   call move_alloc(isrc, src)
   allocate(t3(3,total + m))
   t3(:,1:total) = sgn(:,1:total)
   call move_alloc(t3, sgn)
   allocate(t3(3,total + m))
   t3(:,1:total) = off(:,1:total)
   call move_alloc(t3, off)
   allocate(t3(3,total + m))
   t3(:,1:total) = pos(:,1:total)
   call move_alloc(t3, pos)
   allocate(t1(total + m))
   t1(1:total) = h(1:total)
   call move_alloc(t1, h)
  end subroutine grow
 end subroutine make_ghosts

 !> Positions of the particles and their ghosts, xe(:, 1:n) = x, xe(:, n+k) = S_k x(src) + o_k.
 subroutine ghost_positions(gl, n, x, xe)
  type(ghost_list), intent(in) :: gl
  integer, intent(in) :: n
  real(dp), intent(in) :: x(3,n)
  real(dp), intent(out) :: xe(3,n+gl%n)
  integer :: k
  xe(:,1:n) = x
  do k = 1, gl%n
   xe(:,n+k) = gl%sgn(:,k)*x(:,gl%src(k)) + gl%off(:,k)
  enddo
 end subroutine ghost_positions

 !> Ghost columns of neighbour data d(:, 1:n): copies of their sources' columns, with the rows
 !! position(r) .. position(r)+2 of each position mapped (S x + o) and those of each vector
 !! multiplied by S.
 subroutine ghost_columns(gl, n, d, positions, vectors)
  type(ghost_list), intent(in) :: gl
  integer, intent(in) :: n
  real(dp), intent(inout) :: d(:,:)                !< (rows, n + gl%n)
  integer, intent(in) :: positions(:), vectors(:)  !< first rows of positions and vectors
  integer :: k, r
  do k = 1, gl%n
   d(:,n+k) = d(:,gl%src(k))
   do r = 1, size(positions)
    d(positions(r):positions(r)+2,n+k) = gl%sgn(:,k)*d(positions(r):positions(r)+2,n+k) &
                                         + gl%off(:,k)
   enddo
   do r = 1, size(vectors)
    d(vectors(r):vectors(r)+2,n+k) = gl%sgn(:,k)*d(vectors(r):vectors(r)+2,n+k)
   enddo
  enddo
 end subroutine ghost_columns

 !> Ghost columns of symmetric tensors t(6, 1:n) in Voigt order: S T S of their sources'.
 subroutine ghost_voigt_columns(gl, n, t)
  type(ghost_list), intent(in) :: gl
  integer, intent(in) :: n
  real(dp), intent(inout) :: t(:,:)   !< (6, n + gl%n)
  real(dp) :: s(3)
  integer :: k
  do k = 1, gl%n
   s = gl%sgn(:,k)
   t(:,n+k) = t(:,gl%src(k))*[1.0_dp, 1.0_dp, 1.0_dp, s(1)*s(2), s(2)*s(3), s(1)*s(3)]
  enddo
 end subroutine ghost_voigt_columns

 !> Ghost entries of an integer field (material, flags): their sources' values.
 subroutine ghost_int_columns(gl, n, a)
  type(ghost_list), intent(in) :: gl
  integer, intent(in) :: n
  integer, intent(inout) :: a(:)      !< (n + gl%n)
  integer :: k
  do k = 1, gl%n
   a(n+k) = a(gl%src(k))
  enddo
 end subroutine ghost_int_columns

end module bnd_ghosts
