# Tooth surface undulation of one gear of the pair (docs/model.md §4): a profile
# deviation h(ζ) = H sin(κ ζ + φ) per tooth, positive = material added. The
# fields mirror the parameters undulation.<gear>.* of docs/parameters.md; the
# parameter trace_file is replaced by the trace_* arrays below.

# Values of the field gear.
uint8 PINION=0
uint8 GEAR=1

# Stamp: time from which the profile applies; frame_id: the gear's frame.
std_msgs/Header header

# Which gear carries this profile: PINION or GEAR.
uint8 gear
# Undulation kind, one of: smooth, sinusoidal, periodic, random_phase, random_height, measured.
string kind
# Amplitude H, µm (the mean height for random_height).
float64 amplitude_um
# Mesh harmonic N of a sinusoidal undulation (κ = 2πN/p_b, roll coordinate), dimensionless.
uint32 harmonic
# Wavenumber κ/2π, cycles per metre, 1/m (periodic, random_phase, random_height).
float64 wavenumber_per_m
# Profile coordinate ζ, one of: arc (involute arc from the base circle), roll (roll distance u − u_A).
string coordinate
# Phase φ, rad (sinusoidal, periodic, random_height).
float64 phase_rad
# Distribution of the per-tooth phases of random_phase, one of: uniform, exponential, chi_square, poisson, rayleigh.
string phase_distribution
# Seed of the portable random generator (random_phase, random_height), dimensionless.
uint64 seed
# Explicit per-tooth phases φ_j, rad, tooth 0 first (empty = drawn from the seed).
float64[] phases_rad
# Explicit per-tooth heights H_j of random_height, µm, tooth 0 first (empty = drawn from the seed).
float64[] heights_um

# Measured traces of kind measured, as flat arrays of equal length, one entry
# per measured point (empty = no traces). The points of one tooth come in
# strictly increasing coordinate; rows of different teeth may interleave.
# Tooth index j of each point, 0 .. z−1, dimensionless.
uint32[] trace_tooth
# Profile coordinate ζ of each point (the one chosen by coordinate), mm.
float64[] trace_coordinate_mm
# Deviation h of each point, µm, positive = material added.
float64[] trace_deviation_um
