!> Neighbour search with a uniform cell list: O(N), variable h, OpenMP, gather.
!!
!! Particles i and j are neighbours when |x_i - x_j| < f (h_i + h_j), i.e.
!! inside the support R h_ij of the symmetrised kernel, h_ij = (h_i + h_j)/2, for
!! f = R/2 (the kernel's reach: 1 for the cubic and Wendland kernels, 3/2 for the
!! quintic), or (R/2)(1 + skin) for a reusable list.  The list is symmetric, so every
!! pair force is antisymmetric.  Cells are sized by the mean h (a particle
!! scans the cells within its own reach, about 5 per axis), not the largest, so
!! one large debris particle does not slow everybody down:
!!   1. each particle i gathers, within its own reach 2 f h_i, the neighbours j
!!      with h_j <= h_i (the "own" list A_i; both find each other when h_i = h_j);
!!   2. A is transposed deterministically: j gets i when h_j < h_i (list B_j);
!!   3. the neighbours of i are A_i followed by B_i.
!! The result is a compressed-row list: the neighbours of i are
!! list(start(i) : start(i+1)-1), a function of the positions and h it was
!! built from alone, the same for any thread count.  Storage is counted
!! before it is filled, so no neighbour is ever dropped and there is no cap on
!! neighbour counts.
!!
!! A `neighbour_list` is reused over several steps: built with f = reach (1 + skin)
!! from the reference positions x0 and lengths h0 (caller-owned state, so that
!! a restarted run rebuilds exactly the list it had), it stays valid while every
!! particle satisfies |x_i - x0_i| + reach (h_i - h0_i) <= skin reach h0_i (then no
!! pair closer than reach (h_i + h_j) can be missing); the pair loops skip
!! candidates outside the support.
module neigh_cells
 use sph_kinds, only: dp, i8, min_parallel
 use bnd_ghosts, only: ghost_list, make_ghosts, ghost_positions, max_planes
 implicit none
 private
 public :: build_neighbours, update_neighbours

 !> A reusable neighbour list (its reference positions are kept by the caller).
 type, public :: neighbour_list
  real(dp) :: skin = 0.15_dp             !< extra reach, relative to the support
  real(dp) :: reach = 1.0_dp             !< the kernel's support radius R/2: pairs closer
                                         !< than reach (h_i + h_j) interact
  integer(i8), allocatable :: start(:)   !< neighbours of i: list(start(i):start(i+1)-1)
  integer, allocatable :: list(:)
  integer, allocatable :: count(:)
  integer :: builds = 0                  !< how often it was (re)built
 end type neighbour_list

 !> A cell grid over the particles' bounding box, with positions in cell order.
 type :: cell_grid
  integer :: ndim = 1
  integer :: nc(3) = 1
  real(dp) :: xmin(3) = 0.0_dp
  real(dp) :: size = 1.0_dp
  integer, allocatable :: start(:)     !< first slot of each cell in members (ncell+1)
  integer, allocatable :: members(:)   !< particle indices sorted by cell
  real(dp), allocatable :: xh(:,:)     !< (x, y, z, h) in cell order: contiguous candidates
 end type cell_grid

contains

 !> Make nl valid for (x, h): rebuild it from the reference (x0, h0) when nl is
 !! new and the reference still covers (x, h), else from (x, h), which then
 !! becomes the reference.  h0(1) <= 0 marks a reference not yet set.  With boundary
 !! planes the ghosts of the reference are made at the same time (bnd_ghosts) and the list
 !! covers them as neighbours: rows 1 .. n are the particles', columns up to n + gl%n.
 subroutine update_neighbours(nl, n, ndim, x, h, x0, h0, planes, gl)
  type(neighbour_list), intent(inout) :: nl
  integer, intent(in) :: n, ndim
  real(dp), intent(in) :: x(3,n), h(n)
  real(dp), intent(inout) :: x0(3,n), h0(n)
  real(dp), intent(in) :: planes(3, max_planes)
  type(ghost_list), intent(inout) :: gl
  real(dp), allocatable :: xe(:,:), he(:)
  real(dp) :: f
  logical :: valid
  integer :: i, nt

  valid = h0(1) > 0.0_dp
  if (valid) then
   !$omp parallel do default(none) schedule(static) reduction(.and.:valid) if(n >= min_parallel) &
   !$omp shared(h, h0, n, nl, x, x0)
   do i = 1, n
    valid = valid .and. norm2(x(:,i) - x0(:,i)) + nl%reach*(h(i) - h0(i)) <= &
                        nl%skin*nl%reach*h0(i)
   enddo
   !$omp end parallel do
  endif
  if (valid .and. allocated(nl%start)) return
  if (.not. valid) then
   x0 = x
   h0 = h
  endif
  f = nl%reach*(1.0_dp + nl%skin)
  call make_ghosts(planes, n, x0, h0, f, gl)
  nt = n + gl%n
  if (allocated(nl%start)) then
   if (size(nl%start) /= nt + 1) deallocate(nl%start, nl%count)
  endif
  if (.not. allocated(nl%start)) allocate(nl%start(nt+1), nl%count(nt))
  if (gl%n == 0) then
   call build_neighbours(n, ndim, x0, h0, f, nl%start, nl%list, nl%count)
  else
   allocate(xe(3,nt), he(nt))
   call ghost_positions(gl, n, x0, xe)
   he(1:n) = h0
   he(n+1:nt) = h0(gl%src)
   call build_neighbours(nt, ndim, xe, he, f, nl%start, nl%list, nl%count)
  endif
  nl%builds = nl%builds + 1
 end subroutine update_neighbours

 !> Build the symmetric neighbour list of all n particles for reach f (h_i + h_j).
 !! list is grown when it is too small, never truncated.
 subroutine build_neighbours(n, ndim, x, h, f, start, list, count)
  integer, intent(in) :: n, ndim
  real(dp), intent(in) :: x(3,n), h(n), f
  integer(i8), intent(out) :: start(n+1)
  integer, allocatable, intent(inout) :: list(:)
  integer, intent(out) :: count(n)
  type(cell_grid) :: grid
  integer(i8), allocatable :: astart(:), bstart(:)
  integer, allocatable :: alist(:), acount(:), blist(:), bcount(:)
  integer(i8) :: ka, kb
  integer :: i

  call make_grid(n, ndim, x, h, f, grid)
  allocate(astart(n+1), acount(n), bcount(n), bstart(n+1))
  call gather_own(n, x, h, f, grid, acount, alist)
  call prefix_sum(n, acount, astart)

  call transpose_smaller(n, h, astart, alist, bcount, bstart, blist)

  count = acount + bcount
  call prefix_sum(n, count, start)
  if (.not. allocated(list)) allocate(list(max(start(n+1) - 1, 1_i8)))
  if (size(list, kind=i8) < start(n+1) - 1) then
   deallocate(list)
   allocate(list(start(n+1) - 1 + (start(n+1) - 1)/4))
  endif
  !$omp parallel do default(none) schedule(static) private(ka, kb) if(n >= min_parallel) &
  !$omp shared(alist, astart, blist, bstart, list, n, start)
  do i = 1, n
   ka = astart(i+1) - astart(i)
   kb = bstart(i+1) - bstart(i)
   list(start(i):start(i)+ka-1) = alist(astart(i):astart(i+1)-1)
   list(start(i)+ka:start(i+1)-1) = blist(bstart(i):bstart(i)+kb-1)
  enddo
  !$omp end parallel do
 end subroutine build_neighbours

 !> Step 2: B_j = { i : j in A_i, h_j < h_i }, each ordered by i.  Slabs of i are
 !! counted and filled in parallel at per-slab offsets, so the result is the
 !! serial one whatever the thread count.
 subroutine transpose_smaller(n, h, astart, alist, bcount, bstart, blist)
  !$ use omp_lib, only: omp_get_max_threads
  integer, intent(in) :: n
  real(dp), intent(in) :: h(n)
  integer(i8), intent(in) :: astart(n+1)
  integer, intent(in) :: alist(:)
  integer, intent(out) :: bcount(n)
  integer(i8), intent(out) :: bstart(n+1)
  integer, allocatable, intent(out) :: blist(:)
  integer(i8), allocatable :: slot(:,:)     ! per-slab counts, then per-slab write positions
  integer(i8) :: k, pos, c
  integer :: nslab, slab, t, i, j

  nslab = 1
  !$ nslab = omp_get_max_threads()
  slab = (n + nslab - 1)/nslab
  allocate(slot(n, nslab))
  !$omp parallel do default(none) schedule(static, 1) private(i, j, k) if(n >= min_parallel) &
  !$omp shared(alist, astart, h, n, nslab, slab, slot)
  do t = 1, nslab
   slot(:,t) = 0
   do i = (t - 1)*slab + 1, min(t*slab, n)
    do k = astart(i), astart(i+1) - 1
     j = alist(k)
     if (h(j) < h(i)) slot(j,t) = slot(j,t) + 1
    enddo
   enddo
  enddo
  !$omp end parallel do
  !$omp parallel do default(none) schedule(static) if(n >= min_parallel) &
  !$omp shared(bcount, n, slot)
  do j = 1, n
   bcount(j) = int(sum(slot(j,:)))
  enddo
  !$omp end parallel do
  call prefix_sum(n, bcount, bstart)
  !$omp parallel do default(none) schedule(static) private(t, pos, c) if(n >= min_parallel) &
  !$omp shared(bstart, n, nslab, slot)
  do j = 1, n
   pos = bstart(j)
   do t = 1, nslab
    c = slot(j,t)
    slot(j,t) = pos
    pos = pos + c
   enddo
  enddo
  !$omp end parallel do
  allocate(blist(max(bstart(n+1) - 1, 1_i8)))
  !$omp parallel do default(none) schedule(static, 1) private(i, j, k) if(n >= min_parallel) &
  !$omp shared(alist, astart, blist, h, n, nslab, slab, slot)
  do t = 1, nslab
   do i = (t - 1)*slab + 1, min(t*slab, n)
    do k = astart(i), astart(i+1) - 1
     j = alist(k)
     if (h(j) < h(i)) then
      blist(slot(j,t)) = i
      slot(j,t) = slot(j,t) + 1
     endif
    enddo
   enddo
  enddo
  !$omp end parallel do
 end subroutine transpose_smaller

 !> Step 1 for all particles in one scan: the own lists A_i, concatenated in i order.
 !! Contiguous chunks of particles fill buffers of their own (any thread may take
 !! any chunk), which are joined in chunk order, so the result is deterministic.
 subroutine gather_own(n, x, h, f, grid, acount, alist)
  integer, intent(in) :: n
  real(dp), intent(in) :: x(3,n), h(n), f
  type(cell_grid), intent(in) :: grid
  integer, intent(out) :: acount(n)
  integer, allocatable, intent(out) :: alist(:)
  type :: chunk_buffer
   integer, allocatable :: items(:)
   integer :: used = 0
  end type chunk_buffer
  type(chunk_buffer), allocatable :: buf(:)
  integer, allocatable :: tmp(:)
  integer :: nchunk, csize, ic, i, first, used, need
  integer(i8) :: total, pos

  csize = 256
  nchunk = (n + csize - 1)/csize
  allocate(buf(nchunk))
  !$omp parallel do default(none) schedule(dynamic) private(i, first, used, need, tmp) if(n >= min_parallel) &
  !$omp shared(acount, buf, csize, f, grid, h, n, x)
  do ic = 1, nchunk
   first = (ic - 1)*csize + 1
   allocate(buf(ic)%items(64*csize))
   used = 0
   do i = first, min(first + csize - 1, n)
    call scan_own(i, n, x, h, f, grid, acount(i), buf(ic)%items(used+1:))
    need = used + acount(i)
    if (need >= size(buf(ic)%items)) then      ! full (one slot stays free): grow, rescan i
     allocate(tmp(2*need))
     tmp(1:used) = buf(ic)%items(1:used)
     call move_alloc(tmp, buf(ic)%items)
     call scan_own(i, n, x, h, f, grid, acount(i), buf(ic)%items(used+1:))
    endif
    used = need
   enddo
   buf(ic)%used = used
  enddo
  !$omp end parallel do
  total = 0
  do ic = 1, nchunk
   total = total + buf(ic)%used
  enddo
  allocate(alist(max(total, 1_i8)))
  pos = 0
  do ic = 1, nchunk
   alist(pos+1:pos+buf(ic)%used) = buf(ic)%items(1:buf(ic)%used)
   pos = pos + buf(ic)%used
  enddo
 end subroutine gather_own

 !> Offsets start(1:n+1) of a compressed list with the given counts (start(1) = 1).
 subroutine prefix_sum(n, counts, start)
  integer, intent(in) :: n, counts(n)
  integer(i8), intent(out) :: start(n+1)
  integer :: i
  start(1) = 1
  do i = 1, n
   start(i+1) = start(i) + counts(i)
  enddo
 end subroutine prefix_sum

 !> Sort particles into cells of size f mean(h) by a counting sort (at most ~2n cells).
 subroutine make_grid(n, ndim, x, h, f, grid)
  integer, intent(in) :: n, ndim
  real(dp), intent(in) :: x(3,n), h(n), f
  type(cell_grid), intent(out) :: grid
  real(dp) :: xmax(3), extent(3)
  integer, allocatable :: cell_of(:), fill(:)
  integer :: i, d, c, k, ncell

  grid%ndim = ndim
  grid%xmin = 0.0_dp
  xmax = 0.0_dp
  do d = 1, ndim
   grid%xmin(d) = minval(x(d,:))
   xmax(d) = maxval(x(d,:))
  enddo
  extent = xmax - grid%xmin
  grid%size = max(f*sum(h)/n, tiny(1.0_dp))
  do
   grid%nc = 1
   do d = 1, ndim
    grid%nc(d) = int(min(extent(d)/grid%size, 1.0e9_dp)) + 1
   enddo
   if (real(grid%nc(1),dp)*grid%nc(2)*grid%nc(3) <= 2.0_dp*n + 8.0_dp) exit
   grid%size = grid%size*1.25_dp     ! sparse scene (debris, voids): coarser cells
  enddo
  ncell = grid%nc(1)*grid%nc(2)*grid%nc(3)
  allocate(cell_of(n), grid%start(ncell+1), grid%members(n), fill(ncell))
  fill = 0
  do i = 1, n
   c = cell_index(grid, x(:,i))
   cell_of(i) = c
   fill(c) = fill(c) + 1
  enddo
  grid%start(1) = 1
  do c = 1, ncell
   grid%start(c+1) = grid%start(c) + fill(c)
  enddo
  fill = 0
  do i = 1, n
   c = cell_of(i)
   grid%members(grid%start(c) + fill(c)) = i
   fill(c) = fill(c) + 1
  enddo
  allocate(grid%xh(4,n))
  do k = 1, n
   grid%xh(1:3,k) = x(:,grid%members(k))
   grid%xh(4,k) = h(grid%members(k))
  enddo
 end subroutine make_grid

 !> Squared distance along axis d from xi to the slab of cell column ic (0 inside).
 pure real(dp) function gap2(grid, d, ic, xi)
  type(cell_grid), intent(in) :: grid
  integer, intent(in) :: d, ic
  real(dp), intent(in) :: xi(3)
  real(dp) :: lo, g
  if (d > grid%ndim) then
   gap2 = 0.0_dp
   return
  endif
  lo = grid%xmin(d) + ic*grid%size
  g = max(lo - xi(d), xi(d) - (lo + grid%size), 0.0_dp)
  gap2 = g*g
 end function gap2

 !> Linear (1-based) index of the cell holding position xi.
 pure integer function cell_index(grid, xi)
  type(cell_grid), intent(in) :: grid
  real(dp), intent(in) :: xi(3)
  integer :: ic(3), d
  ic = 0
  do d = 1, grid%ndim
   ic(d) = min(int((xi(d) - grid%xmin(d))/grid%size), grid%nc(d) - 1)
  enddo
  cell_index = 1 + ic(1) + grid%nc(1)*(ic(2) + grid%nc(2)*ic(3))
 end function cell_index

 !> Count the j /= i with h_j <= h_i and |x_i - x_j| < f (h_i + h_j), and store
 !! them in `found` (step 1 of the search, within reach 2 f h_i).  The stored
 !! list is complete only when the count is below size(found) (>= 1), since
 !! the last slot also takes rejected candidates.
 subroutine scan_own(i, n, x, h, f, grid, nfound, found)
  integer, intent(in) :: i, n
  real(dp), intent(in) :: x(3,n), h(n), f
  type(cell_grid), intent(in) :: grid
  integer, intent(out) :: nfound
  integer, intent(inout) :: found(:)
  integer :: lo(3), hi(3), jx, jy, jz, c, k, d
  real(dp) :: xi(3), hi_, dx(3), r2, reach, search2, gz, gy, gx
  integer :: cap

  xi = x(:,i)
  hi_ = h(i)
  search2 = (2.0_dp*f*hi_)**2
  lo = 0
  hi = 0
  do d = 1, grid%ndim
   lo(d) = max(int((xi(d) - 2.0_dp*f*hi_ - grid%xmin(d))/grid%size), 0)
   hi(d) = min(int((xi(d) + 2.0_dp*f*hi_ - grid%xmin(d))/grid%size), grid%nc(d) - 1)
  enddo
  nfound = 0
  cap = size(found)
  do jz = lo(3), hi(3)
   gz = gap2(grid, 3, jz, xi)
   do jy = lo(2), hi(2)
    gy = gz + gap2(grid, 2, jy, xi)
    if (gy >= search2) cycle
    do jx = lo(1), hi(1)
     gx = gy + gap2(grid, 1, jx, xi)
     if (gx >= search2) cycle        ! the cell lies wholly outside the reach of i
     c = 1 + jx + grid%nc(1)*(jy + grid%nc(2)*jz)
     ! Branch-free: every candidate is written to the next free slot, which
     ! only advances on a match (matches are too random to predict).
     do k = grid%start(c), grid%start(c+1) - 1
      dx = xi - grid%xh(1:3,k)
      r2 = dx(1)*dx(1) + dx(2)*dx(2) + dx(3)*dx(3)
      reach = f*(hi_ + grid%xh(4,k))
      found(min(nfound + 1, cap)) = grid%members(k)
      nfound = nfound + merge(1, 0, r2 < reach*reach .and. grid%xh(4,k) <= hi_ &
                                    .and. grid%members(k) /= i)
     enddo
    enddo
   enddo
  enddo
 end subroutine scan_own

end module neigh_cells
