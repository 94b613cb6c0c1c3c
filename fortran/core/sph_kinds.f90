!> Kinds and mathematical constants shared by every module of the Fortran core.
!! Built on iso_c_binding so that the f2py-visible API (which may only use
!! c_double / c_int64_t kinds, see BUILD-NOTES P1) and the internal modules agree.
module sph_kinds
 use iso_c_binding, only: c_double, c_int64_t
 implicit none
 private
 integer, parameter, public :: dp = c_double      !< working real kind (IEEE double)
 integer, parameter, public :: i8 = c_int64_t     !< kind of neighbour-list offsets
 real(dp), parameter, public :: pi = 3.14159265358979323846264338327950288_dp
 !> Loops over fewer particles run on one thread: for them the fork/join costs
 !! more than the work, and on a busy machine spinning threads make it worse.
 integer, parameter, public :: min_parallel = 2000
 !> Particles per chunk of the pair loops' dynamic schedule: neighbour counts are uneven
 !! (free surfaces, debris, ghosts) and the machine may be shared, so threads take chunks as
 !! they finish; a gather loop gives the same bits whatever thread sums a particle.
 integer, parameter, public :: pair_chunk = 64
end module sph_kinds
