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
!! particle satisfies |x_i - x0_i - c| + reach (h_i - h0_i) <= skin reach h0_i for one
!! common displacement c (then no pair closer than reach (h_i + h_j) can be missing: a pair
!! outside the list was reach (1 + skin)(h0_i + h0_j) apart, and x_i - x_j moved by at most
!! |x_i - x0_i - c| + |x_j - x0_j - c|).  Two c are tried: 0, which suits particles of
!! unequal h where the fast ones have the large h (a shock tube), and the midrange of the
!! displacements, so that a body that moves as a whole, or two that move against each
!! other, use the whole skin of the pair before the list is rebuilt.  With boundary planes
!! only c = 0 (a ghost moves as the mirror image of its source).  The pair loops skip
!! candidates outside the support.
module neigh_cells
 use sph_kinds, only: dp, i8, min_parallel
 use bnd_ghosts, only: ghost_list, make_ghosts, ghost_positions, max_planes, plane_none, &
                       moving_planes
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

 !> The own lists A_i of the particles first .. last, concatenated.
 type :: chunk_list
  integer :: first = 1, last = 0
  integer, allocatable :: count(:)      !< |A_i|, i = first .. last
  integer, allocatable :: items(:)
 end type chunk_list
 integer, parameter :: chunk_size = 256   !< particles per chunk of the scan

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
 !! covers them as neighbours: rows 1 .. n are the particles', columns up to n + gl%n.  A
 !! moving wall (whose ghosts move by themselves) makes both anew at every call, at time t [us].
 subroutine update_neighbours(nl, n, ndim, x, h, x0, h0, planes, t, gl)
  type(neighbour_list), intent(inout) :: nl
  integer, intent(in) :: n, ndim
  real(dp), intent(in) :: x(3,n), h(n)
  real(dp), intent(inout) :: x0(3,n), h0(n)
  real(dp), intent(in) :: planes(4, max_planes), t
  type(ghost_list), intent(inout) :: gl
  real(dp), allocatable :: xe(:,:), he(:)
  real(dp) :: f
  logical :: valid
  integer :: nt

  valid = h0(1) > 0.0_dp .and. .not. moving_planes(planes)
  if (valid) valid = covered(n, x, h, x0, h0, nl%skin, nl%reach, [0.0_dp, 0.0_dp, 0.0_dp])
  if (h0(1) > 0.0_dp .and. .not. valid .and. all(nint(planes(1,:)) == plane_none)) &
   valid = covered(n, x, h, x0, h0, nl%skin, nl%reach, common_displacement(n, ndim, x, x0))
  if (valid .and. allocated(nl%start)) return
  if (.not. valid) then
   x0 = x
   h0 = h
  endif
  f = nl%reach*(1.0_dp + nl%skin)
  call make_ghosts(planes, t, n, x0, h0, f, gl)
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

 !> Whether every particle is still covered by the list of reference (x0, h0) and skin:
 !! |x - x0 - c| + reach (h - h0) <= skin reach h0 for the common displacement c [cm].
 logical function covered(n, x, h, x0, h0, skin, reach, c)
  integer, intent(in) :: n
  real(dp), intent(in) :: x(3,n), h(n), x0(3,n), h0(n), skin, c(3)
  real(dp), intent(in) :: reach      !< the kernel's support radius R/2 (see the header)
  integer :: i
  covered = .true.
  !$omp parallel do default(none) schedule(static) reduction(.and.:covered) &
  !$omp if(n >= min_parallel) shared(c, h, h0, n, reach, skin, x, x0)
  do i = 1, n
   covered = covered .and. norm2(x(:,i) - x0(:,i) - c) + reach*(h(i) - h0(i)) <= &
                           skin*reach*h0(i)
  enddo
  !$omp end parallel do
 end function covered

 !> Midrange (min + max)/2 of the displacements x - x0 along each of the ndim axes [cm].
 function common_displacement(n, ndim, x, x0) result(c)
  integer, intent(in) :: n, ndim
  real(dp), intent(in) :: x(3,n), x0(3,n)
  real(dp) :: c(3), lo(3), hi(3)
  integer :: i
  lo = huge(1.0_dp)
  hi = -huge(1.0_dp)
  !$omp parallel do default(none) schedule(static) reduction(min:lo) reduction(max:hi) &
  !$omp if(n >= min_parallel) shared(n, x, x0)
  do i = 1, n
   lo = min(lo, x(:,i) - x0(:,i))
   hi = max(hi, x(:,i) - x0(:,i))
  enddo
  !$omp end parallel do
  c = 0.0_dp
  c(1:ndim) = 0.5_dp*(lo(1:ndim) + hi(1:ndim))
 end function common_displacement

 !> Build the symmetric neighbour list of all n particles for reach f (h_i + h_j).
 !! list is grown when it is too small, never truncated.  The own lists A_i are scanned
 !! into per-chunk arrays, counted with their transposes B_j, and both are written straight
 !! into list: besides list, the build holds the A lists once.
 subroutine build_neighbours(n, ndim, x, h, f, start, list, count)
  integer, intent(in) :: n, ndim
  real(dp), intent(in) :: x(3,n), h(n), f
  integer(i8), intent(out) :: start(n+1)
  integer, allocatable, intent(inout) :: list(:)
  integer, intent(out) :: count(n)
  type(cell_grid) :: grid
  type(chunk_list), allocatable :: own(:)
  integer(i8), allocatable :: slot(:,:)
  integer, allocatable :: acount(:), bcount(:)
  integer(i8) :: need
  integer :: nslab

  call make_grid(n, ndim, x, h, f, grid)
  allocate(acount(n), bcount(n))
  call gather_own(n, x, h, f, grid, acount, own)
  call count_smaller(n, h, own, bcount, nslab, slot)
  count = acount + bcount
  call prefix_sum(n, count, start)
  need = start(n+1) - 1
  if (allocated(list)) then
   if (size(list, kind=i8) < need) deallocate(list)
  endif
  if (.not. allocated(list)) allocate(list(max(need + need/4, 1_i8)))
  call fill_own(n, own, start, list)
  call fill_smaller(n, h, start, acount, nslab, slot, list)
 end subroutine build_neighbours

 !> Step 2, counting: how many i have j in A_i with h_j < h_i (bcount(j)), and for each slab
 !! of i the place of its first such i among them (slot(j, slab), 0-based), so that the
 !! filling in parallel slabs orders each B_j by i whatever the thread count.
 subroutine count_smaller(n, h, own, bcount, nslab, slot)
  !$ use omp_lib, only: omp_get_max_threads
  integer, intent(in) :: n
  real(dp), intent(in) :: h(n)
  type(chunk_list), intent(in) :: own(:)
  integer, intent(out) :: bcount(n), nslab
  integer(i8), allocatable, intent(out) :: slot(:,:)
  integer(i8) :: pos, c
  integer :: t, j

  nslab = 1
  !$ nslab = omp_get_max_threads()
  nslab = max(1, min(nslab, size(own)))
  allocate(slot(n, nslab))
  !$omp parallel do default(none) schedule(static, 1) if(n >= min_parallel) &
  !$omp shared(h, n, nslab, own, slot)
  do t = 1, nslab
   slot(:,t) = 0
   call visit_smaller(t, nslab, n, h, own, slot(:,t))
  enddo
  !$omp end parallel do
  !$omp parallel do default(none) schedule(static) private(t, pos, c) if(n >= min_parallel) &
  !$omp shared(bcount, n, nslab, slot)
  do j = 1, n
   pos = 0
   do t = 1, nslab
    c = slot(j,t)
    slot(j,t) = pos
    pos = pos + c
   enddo
   bcount(j) = int(pos)
  enddo
  !$omp end parallel do
 end subroutine count_smaller

 !> For slab t of nslab (a contiguous range of chunks): add 1 to cnt(j) for each i of the
 !! slab with j in A_i and h_j < h_i.
 subroutine visit_smaller(t, nslab, n, h, own, cnt)
  integer, intent(in) :: t, nslab, n
  real(dp), intent(in) :: h(n)
  type(chunk_list), intent(in) :: own(:)
  integer(i8), intent(inout) :: cnt(n)
  integer :: ic, i, k, j, pos
  do ic = slab_first(t, nslab, size(own)), slab_first(t + 1, nslab, size(own)) - 1
   pos = 0
   do i = own(ic)%first, own(ic)%last
    do k = pos + 1, pos + own(ic)%count(i - own(ic)%first + 1)
     j = own(ic)%items(k)
     if (h(j) < h(i)) cnt(j) = cnt(j) + 1
    enddo
    pos = pos + own(ic)%count(i - own(ic)%first + 1)
   enddo
  enddo
 end subroutine visit_smaller

 !> First chunk of slab t when nchunk chunks are cut into nslab contiguous slabs.
 pure integer function slab_first(t, nslab, nchunk)
  integer, intent(in) :: t, nslab, nchunk
  slab_first = int((int(t - 1, i8)*nchunk)/nslab) + 1
 end function slab_first

 !> Step 3, own part: list(start(i) : start(i) + |A_i| - 1) = A_i; each chunk is freed once copied.
 subroutine fill_own(n, own, start, list)
  integer, intent(in) :: n
  type(chunk_list), intent(inout) :: own(:)
  integer(i8), intent(in) :: start(n+1)
  integer, intent(inout) :: list(:)
  integer :: ic
  !$omp parallel do default(none) schedule(static) if(n >= min_parallel) &
  !$omp shared(list, own, start)
  do ic = 1, size(own)
   call copy_rows(own(ic), start, list)     ! row by row: each B_i follows its A_i
   deallocate(own(ic)%items)
  enddo
  !$omp end parallel do
 end subroutine fill_own

 !> The A rows of one chunk into their places in list.
 subroutine copy_rows(c, start, list)
  type(chunk_list), intent(in) :: c
  integer(i8), intent(in) :: start(:)
  integer, intent(inout) :: list(:)
  integer :: i, pos, k
  pos = 0
  do i = c%first, c%last
   k = c%count(i - c%first + 1)
   list(start(i):start(i)+k-1) = c%items(pos+1:pos+k)
   pos = pos + k
  enddo
 end subroutine copy_rows

 !> Step 3, transposed part: B_j = { i : j in A_i, h_j < h_i }, ordered by i, after A_j in
 !! list; A_i is read back from list, slabs of i filled in parallel at their slot offsets.
 subroutine fill_smaller(n, h, start, acount, nslab, slot, list)
  integer, intent(in) :: n, nslab
  real(dp), intent(in) :: h(n)
  integer(i8), intent(in) :: start(n+1)
  integer, intent(in) :: acount(n)
  integer(i8), intent(inout) :: slot(n, nslab)
  integer, intent(inout) :: list(:)
  integer(i8) :: k
  integer :: t, i, j, nchunk, lo, hi
  nchunk = (n + chunk_size - 1)/chunk_size
  !$omp parallel do default(none) schedule(static, 1) private(i, j, k, lo, hi) if(n >= min_parallel) &
  !$omp shared(acount, h, list, n, nchunk, nslab, slot, start)
  do t = 1, nslab
   lo = (slab_first(t, nslab, nchunk) - 1)*chunk_size + 1
   hi = min((slab_first(t + 1, nslab, nchunk) - 1)*chunk_size, n)
   do i = lo, hi
    do k = start(i), start(i) + acount(i) - 1
     j = list(k)
     if (h(j) < h(i)) then
      list(start(j) + acount(j) + slot(j,t)) = i
      slot(j,t) = slot(j,t) + 1
     endif
    enddo
   enddo
  enddo
  !$omp end parallel do
 end subroutine fill_smaller

 !> Step 1 for all particles in one scan: the own lists A_i of each chunk of chunk_size
 !! consecutive particles.  A chunk is scanned into a scratch buffer of the thread (any
 !! thread may take any chunk; the buffer grows as needed and is reused) and kept at its
 !! exact size, so the result is deterministic and no memory is held beyond the lists and
 !! one buffer per thread.
 subroutine gather_own(n, x, h, f, grid, acount, own)
  integer, intent(in) :: n
  real(dp), intent(in) :: x(3,n), h(n), f
  type(cell_grid), intent(in) :: grid
  integer, intent(out) :: acount(n)
  type(chunk_list), allocatable, intent(out) :: own(:)
  integer, allocatable :: scratch(:), tmp(:)
  integer :: nchunk, ic, i, used, need

  nchunk = (n + chunk_size - 1)/chunk_size
  allocate(own(nchunk))
  !$omp parallel default(none) private(ic, i, used, need, scratch, tmp) if(n >= min_parallel) &
  !$omp shared(acount, f, grid, h, n, nchunk, own, x)
  allocate(scratch(64*chunk_size))
  !$omp do schedule(dynamic)
  do ic = 1, nchunk
   own(ic)%first = (ic - 1)*chunk_size + 1
   own(ic)%last = min(ic*chunk_size, n)
   used = 0
   do i = own(ic)%first, own(ic)%last
    call scan_own(i, n, x, h, f, grid, acount(i), scratch(used+1:))
    need = used + acount(i)
    if (need >= size(scratch)) then      ! full (one slot stays free): grow, rescan i
     allocate(tmp(2*need))
     tmp(1:used) = scratch(1:used)
     call move_alloc(tmp, scratch)
     call scan_own(i, n, x, h, f, grid, acount(i), scratch(used+1:))
    endif
    used = need
   enddo
   own(ic)%items = scratch(1:used)
   own(ic)%count = acount(own(ic)%first:own(ic)%last)
  enddo
  !$omp end do
  !$omp end parallel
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
  integer :: lo(3), hi(3), ja, jb, jy, jz, c, k, d
  real(dp) :: xi(3), hi_, dx(3), r2, reach, search2, gz, gy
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
    ! The cells of the row within the reach of i are one run jx = ja .. jb (the reach is
    ! convex), and their members one contiguous run of the cell order: one loop, no per-cell
    ! overhead (a cell holds only a few particles).
    ja = lo(1)
    do while (ja <= hi(1))
     if (gy + gap2(grid, 1, ja, xi) < search2) exit
     ja = ja + 1
    enddo
    jb = hi(1)
    do while (jb >= ja)
     if (gy + gap2(grid, 1, jb, xi) < search2) exit
     jb = jb - 1
    enddo
    if (jb < ja) cycle                ! the row lies wholly outside the reach of i
    c = 1 + grid%nc(1)*(jy + grid%nc(2)*jz)
    ! Branch-free: every candidate is written to the next free slot, which
    ! only advances on a match (matches are too random to predict).
    do k = grid%start(c + ja), grid%start(c + jb + 1) - 1
     dx = xi - grid%xh(1:3,k)
     r2 = dx(1)*dx(1) + dx(2)*dx(2) + dx(3)*dx(3)
     reach = f*(hi_ + grid%xh(4,k))
     found(min(nfound + 1, cap)) = grid%members(k)
     nfound = nfound + merge(1, 0, r2 < reach*reach .and. grid%xh(4,k) <= hi_ &
                                   .and. grid%members(k) /= i)
    enddo
   enddo
  enddo
 end subroutine scan_own

end module neigh_cells
