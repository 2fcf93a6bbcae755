# Sourced by the tests of the hoist following the trolley on the coarse bridge's RAIL
# (test_transient_travel_force.sh, test_transient_coupled_travel.sh): the paper's
# pre-tensioned lift (m2 = 1800 kg, RK4 at 1e-4 s for 7 s) with the structure's first 10
# modes, the trolley at a position of the rail.
# travel_case FILE TITLE POSITION WHEELBASE "the [transient] table's lines": the case.
travel_case() {
  cat > "$1" <<TOML
title = "$2"
[hoist]
m2 = 1800.0
g = 9.81
[startup]
mode = "tensioned"
[drive]
kind = "speed_limited"
torque_factor = 2
[simulation]
duration_s = 7.0
integrator = "rk4"
h_s = 1e-4
[structure]
mesh = "$PWD/meshes/bridge_coarse.inp"
nev = 10
[trolley]
position_m = $3
wheelbase_m = $4
[transient]
$5
TOML
}
