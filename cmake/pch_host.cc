// Host of a precompiled header (cmake/TouchlineHelpers.cmake,
// touchline_add_pch_hosts): CMake compiles the header with this target's
// flags, and every Touchline target reuses it. Nothing else is built here.
