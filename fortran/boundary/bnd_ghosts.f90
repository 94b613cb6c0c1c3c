!> Ghost particles: transformed copies of the particles near a boundary plane, which the pair
!! passes see as neighbours (columns n+1 .. n+ng of their neighbour data) but never step.
!!
!! A ghost k is its source particle src(k) seen through an affine map of positions
!! x' = S x + o with a diagonal S of signs, of velocities v' = V v + w (V diagonal signs) and
!! of symmetric tensors T'_ab = t_a t_b T_ab (Voigt component ab of the source scaled by the
!! signs t); scalars are copied.  This is how each field declares it transforms
!! (sphinxpy/physics/registry.py, Field.transform: a "vector" is a velocity here).  Per plane:
!!
!!   reflect (symmetry plane x_a = c)    S_aa = V_aa = t_a = -1, o_a = 2c: the mirror image;
!!   wall, free slip, at c(t) = c + u t  as reflect, with w_a = 2u (the normal velocity
!!                                       mirrored about the wall's) and c taken at time t;
!!   wall, no slip                       positions mirrored, V = -I, w = 2u e_a (the velocity
!!                                       relative to the wall reversed), t = 1 (tensors
!!                                       copied: the shear traction carries across);
!!   periodic lower L1, upper L2         S = V = t = 1, o_a = +-(L2 - L1): the particles near
!!                                       one face seen beyond the other.
!! Planes are applied in turn, the later ones to the ghosts of the earlier ones as well (the
!! maps compose), so two planes that meet make the corner image too.
!!
!! The ghost list is made when the neighbour list is built, from the reference positions and
!! smoothing lengths (x0, h0) of that build: a particle j is a source when its distance to the
!! plane is below f (h0_j + max h0), the farthest any ghost of it can be from a neighbour i
!! (|x_i - x'_j| >= d_i + d_j), f = 1 + skin the list's reach.  The ghosts move with their
!! sources, so the list stays valid exactly as long as the neighbour list does; a moving wall
!! moves its ghosts by itself, so with one the lists are made anew at every step.
!! Planes (the controls' `planes`): per plane a kind (plane_* below), an axis (1, 2, 3) and two
!! numbers: the position [cm] and the normal speed [cm/us] of a reflecting plane or wall, the
!! lower and upper position [cm] of a periodic pair.
module bnd_ghosts
 use sph_kinds, only: dp
 implicit none
 private
 public :: make_ghosts, ghost_positions, ghost_columns, ghost_voigt_columns, ghost_int_columns, &
           moving_planes, enforce_planes

 integer, parameter, public :: max_planes = 6
 integer, parameter, public :: plane_none = 0, plane_reflect = 1, plane_wall = 2, &
                               plane_wall_no_slip = 3, plane_periodic = 4

 !> The ghosts of one neighbour-list build.
 type, public :: ghost_list
  integer :: n = 0                        !< number of ghosts
  integer, allocatable :: src(:)          !< source particle of each ghost (1 .. n owned)
  real(dp), allocatable :: sgn(:,:)       !< (3, n) diagonal of S (positions)
  real(dp), allocatable :: off(:,:)       !< (3, n) offset o [cm]
  real(dp), allocatable :: vsgn(:,:)      !< (3, n) diagonal of V (velocities)
  real(dp), allocatable :: voff(:,:)      !< (3, n) velocity offset w [cm/us]
  real(dp), allocatable :: tsgn(:,:)      !< (3, n) tensor signs t
 end type ghost_list

contains

 !> The ghosts of n particles at reference positions x0 [cm] with h0 [cm], for reach f (h_i + h_j),
 !! with the planes at time t [us].
 subroutine make_ghosts(planes, t, n, x0, h0, f, gl)
  real(dp), intent(in) :: planes(4, max_planes)
  real(dp), intent(in) :: t
  integer, intent(in) :: n
  real(dp), intent(in) :: x0(3,n), h0(n), f
  type(ghost_list), intent(inout) :: gl
  integer, allocatable :: src(:)
  real(dp), allocatable :: map(:,:), pos(:,:), h(:)
  real(dp) :: hmax
  integer :: p, k, total, kind, before

  gl%n = 0
  if (allocated(gl%src)) deallocate(gl%src, gl%sgn, gl%off, gl%vsgn, gl%voff, gl%tsgn)
  if (n == 0 .or. all(nint(planes(1,:)) == plane_none)) return
  hmax = maxval(h0)
  ! the images so far: the particles themselves (identity maps), then the ghosts of each plane;
  ! map rows: 1-3 S, 4-6 o, 7-9 V, 10-12 w, 13-15 t
  allocate(src(n), map(15,n), pos(3,n), h(n))
  do k = 1, n
   src(k) = k
  enddo
  map = 0.0_dp
  map(1:3,:) = 1.0_dp
  map(7:9,:) = 1.0_dp
  map(13:15,:) = 1.0_dp
  pos = x0
  h = h0
  total = n
  do p = 1, max_planes
   kind = nint(planes(1,p))
   if (kind == plane_none) cycle
   before = total            ! the images a plane maps: those made before it
   if (kind == plane_periodic) then
    call add_images(p, 1)    ! the particles near the lower face, beyond the upper one
    call add_images(p, 2)    ! and those near the upper face, below the lower one
   else
    call add_images(p, 0)
   endif
  enddo
  gl%n = total - n
  allocate(gl%src(gl%n), gl%sgn(3,gl%n), gl%off(3,gl%n), gl%vsgn(3,gl%n), gl%voff(3,gl%n), &
           gl%tsgn(3,gl%n))
  gl%src = src(n+1:total)
  gl%sgn = map(1:3,n+1:total)
  gl%off = map(4:6,n+1:total)
  gl%vsgn = map(7:9,n+1:total)
  gl%voff = map(10:12,n+1:total)
  gl%tsgn = map(13:15,n+1:total)

 contains

  !> The images through plane p of the images so far that lie within reach of it (face: 0 a
  !! reflecting plane or wall, 1 the lower face of a periodic pair, 2 its upper face).
  subroutine add_images(p, face)
   integer, intent(in) :: p, face
   real(dp) :: pm(15)
   integer :: a, k, m
   a = nint(planes(2,p))
   m = count([(near(p, face, pos(a,k), h(k)), k = 1, before)])
   call grow(m)
   call plane_map(p, face, pm)
   do k = 1, before
    if (.not. near(p, face, pos(a,k), h(k))) cycle
    total = total + 1
    src(total) = src(k)
    ! compose: the plane's map after the image's own
    map(1:3,total) = pm(1:3)*map(1:3,k)
    map(4:6,total) = pm(1:3)*map(4:6,k) + pm(4:6)
    map(7:9,total) = pm(7:9)*map(7:9,k)
    map(10:12,total) = pm(7:9)*map(10:12,k) + pm(10:12)
    map(13:15,total) = pm(13:15)*map(13:15,k)
    pos(:,total) = pm(1:3)*pos(:,k) + pm(4:6)
    h(total) = h(k)
   enddo
  end subroutine add_images

  !> Whether an image at coordinate xa [cm] along plane p's axis, of smoothing length hk [cm],
  !! is within reach of the face (as in add_images).
  logical function near(p, face, xa, hk)
   integer, intent(in) :: p, face
   real(dp), intent(in) :: xa, hk
   real(dp) :: reach
   reach = f*(hk + hmax)
   select case (face)
   case (1)
    near = xa - planes(3,p) < reach
   case (2)
    near = planes(4,p) - xa < reach
   case default
    near = abs(xa - (planes(3,p) + planes(4,p)*t)) < reach
   end select
  end function near

  !> Room for m more images.
  subroutine grow(m)
   integer, intent(in) :: m
   integer, allocatable :: isrc(:)
   real(dp), allocatable :: t2(:,:), t1(:)
   if (total + m <= size(src)) return
   allocate(isrc(total + m))
   isrc(1:total) = src(1:total)
   call move_alloc(isrc, src)
   allocate(t2(15,total + m))
   t2(:,1:total) = map(:,1:total)
   call move_alloc(t2, map)
   allocate(t2(3,total + m))
   t2(:,1:total) = pos(:,1:total)
   call move_alloc(t2, pos)
   allocate(t1(total + m))
   t1(1:total) = h(1:total)
   call move_alloc(t1, h)
  end subroutine grow

  !> The map of plane p (face as in add_images) at time t: S, o, V, w, t in rows as map's.
  subroutine plane_map(p, face, pm)
   integer, intent(in) :: p, face
   real(dp), intent(out) :: pm(15)
   real(dp) :: c, u
   integer :: a
   a = nint(planes(2,p))
   pm = 0.0_dp
   pm(1:3) = 1.0_dp
   pm(7:9) = 1.0_dp
   pm(13:15) = 1.0_dp
   if (face == 1) then
    pm(3+a) = planes(4,p) - planes(3,p)
    return
   elseif (face == 2) then
    pm(3+a) = planes(3,p) - planes(4,p)
    return
   endif
   u = planes(4,p)
   c = planes(3,p) + u*t
   pm(a) = -1.0_dp
   pm(3+a) = 2.0_dp*c
   if (nint(planes(1,p)) == plane_wall_no_slip) then
    pm(7:9) = -1.0_dp
   else
    pm(6+a) = -1.0_dp
    pm(12+a) = -1.0_dp
   endif
   pm(9+a) = 2.0_dp*u
  end subroutine plane_map
 end subroutine make_ghosts

 !> Whether a plane moves (a wall with a normal speed): its ghosts are then made at every step.
 logical function moving_planes(planes)
  real(dp), intent(in) :: planes(4, max_planes)
  integer :: p, kind
  moving_planes = .false.
  do p = 1, max_planes
   kind = nint(planes(1,p))
   if (kind /= plane_none .and. kind /= plane_periodic) &
    moving_planes = moving_planes .or. planes(4,p) /= 0.0_dp
  enddo
 end function moving_planes

 !> Particles that crossed a plane by the end of a step at time t [us]: one that left a periodic
 !! pair through a face re-enters through the other (x_a -+ L); one behind a reflecting plane or
 !! wall is put back as its mirror image (x, v and a mirrored about the plane, v_a about the
 !! wall's speed).  Positions [cm], velocities [cm/us], accelerations [cm/us^2].
 subroutine enforce_planes(planes, t, n, x, v, acc)
  real(dp), intent(in) :: planes(4, max_planes), t
  integer, intent(in) :: n
  real(dp), intent(inout) :: x(3,n), v(3,n), acc(3,n)
  real(dp) :: c, u, span
  integer :: p, a, i, kind
  do p = 1, max_planes
   kind = nint(planes(1,p))
   if (kind == plane_none) cycle
   a = nint(planes(2,p))
   if (kind == plane_periodic) then
    span = planes(4,p) - planes(3,p)
    do i = 1, n
     if (x(a,i) < planes(3,p)) x(a,i) = x(a,i) + span
     if (x(a,i) >= planes(4,p)) x(a,i) = x(a,i) - span
    enddo
    cycle
   endif
   ! the side of a reflecting plane or wall the particles are on is the side of the bulk
   u = planes(4,p)
   c = planes(3,p) + u*t
   if (count(x(a,:) >= c) >= count(x(a,:) < c)) then
    do i = 1, n
     if (x(a,i) < c) call mirror(i)
    enddo
   else
    do i = 1, n
     if (x(a,i) > c) call mirror(i)
    enddo
   endif
  enddo
 contains
  !> Put particle i back as its mirror image in the plane.
  subroutine mirror(i)
   integer, intent(in) :: i
   x(a,i) = 2.0_dp*c - x(a,i)
   v(a,i) = 2.0_dp*u - v(a,i)
   acc(a,i) = -acc(a,i)
  end subroutine mirror
 end subroutine enforce_planes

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
 !! position(r) .. position(r)+2 of each position mapped (S x + o) and those of each velocity
 !! mapped (V v + w).
 subroutine ghost_columns(gl, n, d, positions, velocities)
  type(ghost_list), intent(in) :: gl
  integer, intent(in) :: n
  real(dp), intent(inout) :: d(:,:)                   !< (rows, n + gl%n)
  integer, intent(in) :: positions(:), velocities(:)  !< first rows of positions and velocities
  integer :: k, r
  do k = 1, gl%n
   d(:,n+k) = d(:,gl%src(k))
   do r = 1, size(positions)
    d(positions(r):positions(r)+2,n+k) = gl%sgn(:,k)*d(positions(r):positions(r)+2,n+k) &
                                         + gl%off(:,k)
   enddo
   do r = 1, size(velocities)
    d(velocities(r):velocities(r)+2,n+k) = gl%vsgn(:,k)*d(velocities(r):velocities(r)+2,n+k) &
                                           + gl%voff(:,k)
   enddo
  enddo
 end subroutine ghost_columns

 !> Ghost columns of symmetric tensors t(6, 1:n) in Voigt order: their sources' with component
 !! ab scaled by t_a t_b.
 subroutine ghost_voigt_columns(gl, n, t)
  type(ghost_list), intent(in) :: gl
  integer, intent(in) :: n
  real(dp), intent(inout) :: t(:,:)   !< (6, n + gl%n)
  real(dp) :: s(3)
  integer :: k
  do k = 1, gl%n
   s = gl%tsgn(:,k)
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
