/* Every input error of the .inp reader returns FH_EXIT_BADINPUT (exit status 2) with a
 * message that names the right file:line and says what was wrong. Each case is a small
 * deck whose offending line is known by construction. */
#include "testlib.h"
#include "fem/reader/fem_inp.h"
#include <string.h>

#define HEAD "*NODE\n1, 0, 0, 0\n2, 1, 0, 0\n3, 1, 1, 0\n"          /* lines 1-4 */
#define MAT "*MATERIAL, NAME=steel\n*ELASTIC\n2.1e11, 0.3\n"          /* 3 lines */
#define BEAM HEAD "*ELEMENT, TYPE=B31, ELSET=b\n1, 1, 2\n"             /* lines 5-6 */
#define DYN HEAD "*STEP\n*DYNAMIC, DIRECT\n0.01, 1.\n"                 /* lines 5-7: an open dynamic step */
#define AMP "*AMPLITUDE, NAME=a\n0., 0., 1., 1.\n"                    /* 2 lines */

typedef struct err_case {
    const char *name;
    const char *deck;
    const char *where;         /* must appear in the message, e.g. "e.inp:6:" */
    const char *what;          /* and so must this */
} err_case;

static const err_case cases[] = {
    { "missing_node_in_element", HEAD "*ELEMENT, TYPE=B31\n1, 1, 9\n", "e.inp:6:", "node 9 is not defined" },
    { "duplicate_node_id", HEAD "*NODE\n5, 0, 0, 1\n2, 0, 0, 2\n", "e.inp:7:", "duplicate node id 2" },
    { "duplicate_element_id", BEAM "*ELEMENT, TYPE=B31\n1, 2, 3\n", "e.inp:8:", "duplicate element id 1" },
    { "unsupported_element_type", HEAD "*ELEMENT, TYPE=C3D8, ELSET=x\n1, 1, 2, 3, 1, 2, 3, 1, 2\n", "e.inp:5:", "element type C3D8 is not supported" },
    { "element_too_few_nodes", HEAD "*ELEMENT, TYPE=S4\n1, 1, 2, 3\n", "e.inp:6:", "too few values" },
    { "element_too_many_nodes", HEAD "*ELEMENT, TYPE=S3\n1, 1, 2, 3, 1\n", "e.inp:6:", "too many nodes" },
    { "element_node_twice", HEAD "*ELEMENT, TYPE=S3\n1, 1, 2, 2\n", "e.inp:6:", "node 2 twice" },
    { "section_without_material", BEAM "*BEAM SECTION, ELSET=b, SECTION=RECT\n0.1, 0.1\n", "e.inp:7:", "no material" },
    { "section_unknown_material", BEAM "*BEAM SECTION, ELSET=b, MATERIAL=wood, SECTION=RECT\n0.1, 0.1\n", "e.inp:7:", "unknown material wood" },
    { "material_without_elastic", BEAM "*MATERIAL, NAME=m\n*DENSITY\n1.\n*BEAM SECTION, ELSET=b, MATERIAL=m, SECTION=RECT\n0.1, 0.1\n", "e.inp:10:", "has no *ELASTIC" },
    { "section_elset_never_defined", BEAM MAT "*BEAM SECTION, ELSET=nothere, MATERIAL=steel, SECTION=RECT\n0.1, 0.1\n", "e.inp:10:", "element set nothere is not defined" },
    { "boundary_nset_never_defined", HEAD "*BOUNDARY\nsupports, 1, 3\n", "e.inp:6:1:", "node set supports is not defined" },
    { "nset_from_undefined_elset", HEAD "*NSET, NSET=a, ELSET=ghost\n", "e.inp:5:", "element set ghost is not defined" },
    { "set_item_set_undefined", HEAD "*NSET, NSET=a\n1, other\n", "e.inp:6:4:", "node set other is not defined" },
    { "set_item_node_undefined", HEAD "*NSET, NSET=a\n1, 44\n", "e.inp:6:4:", "node 44 is not defined" },
    { "element_without_section", BEAM MAT, "e.inp:6:", "element 1 (B31) has no section" },
    { "number_does_not_parse", "*NODE\n1, 0, 0, 0\n2, 1.0, 2.x, 0\n", "e.inp:3:9:", "expected a coordinate, found '2.x'" },
    { "number_nan_refused", "*NODE\n1, 0, nan, 0\n", "e.inp:2:", "found 'nan'" },
    { "integer_does_not_parse", "*NODE\n1.5, 0, 0, 0\n", "e.inp:2:1:", "expected a node id (an integer)" },
    { "node_too_few_values", "*NODE\n1, 0, 0, 0\n2\n", "e.inp:3:", "too few values" },
    { "elastic_too_few_values", HEAD "*MATERIAL, NAME=m\n*ELASTIC\n2e11\n", "e.inp:7:", "too few values" },
    { "elastic_bad_poisson", HEAD "*MATERIAL, NAME=m\n*ELASTIC\n2e11, 0.5\n", "e.inp:7:", "Poisson" },
    { "elastic_outside_material", HEAD "*ELASTIC\n2e11, 0.3\n", "e.inp:5:", "must follow a *MATERIAL" },
    { "beam_section_too_few_dims", BEAM MAT "*BEAM SECTION, ELSET=b, MATERIAL=steel, SECTION=BOX\n0.1, 0.1, 0.01\n", "e.inp:11:", "too few values" },
    { "beam_section_unknown_shape", BEAM MAT "*BEAM SECTION, ELSET=b, MATERIAL=steel, SECTION=HEX\n0.1\n", "e.inp:10:", "beam section type HEX" },
    { "shell_section_on_beam", BEAM MAT "*SHELL SECTION, ELSET=b, MATERIAL=steel\n0.01\n", "e.inp:10:", "cannot apply to element 1 of type B31" },
    { "two_sections_one_element", BEAM MAT "*BEAM SECTION, ELSET=b, MATERIAL=steel, SECTION=CIRC\n0.1\n*BEAM SECTION, ELSET=b, MATERIAL=steel, SECTION=CIRC\n0.2\n",
      "e.inp:12:", "already has a section (e.inp:10)" },
    { "spring2_bad_dof", HEAD "*ELEMENT, TYPE=SPRING2, ELSET=s\n1, 1, 2\n*SPRING, ELSET=s\n1, 7\n1e3\n", "e.inp:8:4:", "DOF must be 1..6" },
    { "unknown_keyword", HEAD "*TIE, NAME=t\na, b\n", "e.inp:5:", "unknown keyword *TIE" },
    { "surface_refused_with_hint", HEAD "*SURFACE, NAME=s\n", "e.inp:5:", "surfaces are not supported" },
    { "unknown_parameter", HEAD "*NSET, NSET=a, COLOUR=red\n1\n", "e.inp:5:", "parameter COLOUR of *NSET is not supported" },
    { "second_part_refused", "*PART, NAME=p\n*NODE\n1, 0, 0, 0\n*END PART\n*PART, NAME=q\n", "e.inp:5:", "only a single part" },
    { "part_never_instanced", "*PART, NAME=p\n*NODE\n1, 0, 0, 0\n*END PART\n", "e.inp:1:", "never instanced" },
    { "part_without_end", "*PART, NAME=p\n*NODE\n1, 0, 0, 0\n", "e.inp:1:", "has no *END PART" },
    { "instance_moved_refused", "*PART, NAME=p\n*END PART\n*ASSEMBLY, NAME=a\n*INSTANCE, NAME=i, PART=p\n0., 0., 1.5\n", "e.inp:5:", "moved or rotated instances" },
    { "instance_of_unknown_part", "*PART, NAME=p\n*END PART\n*ASSEMBLY, NAME=a\n*INSTANCE, NAME=i, PART=z\n", "e.inp:4:", "part z" },
    { "set_in_part_and_assembly", "*PART, NAME=p\n*NODE\n1, 0, 0, 0\n*NSET, NSET=s\n1\n*END PART\n*ASSEMBLY, NAME=a\n*INSTANCE, NAME=i, PART=p\n*END INSTANCE\n*NSET, NSET=S, INSTANCE=i\n1\n",
      "e.inp:10:", "defined in the part and again in the assembly" },
    { "wrong_instance_parameter", "*PART, NAME=p\n*NODE\n1, 0, 0, 0\n*END PART\n*ASSEMBLY, NAME=a\n*INSTANCE, NAME=i, PART=p\n*END INSTANCE\n*NSET, NSET=t, INSTANCE=j\n1\n",
      "e.inp:8:", "INSTANCE=j is not the instance" },
    { "orientation_refused", HEAD "*ORIENTATION, NAME=o\n1, 0, 0, 0, 1, 0\n", "e.inp:5:", "orientations are not supported" },
    { "data_line_before_keyword", "1, 0, 0, 0\n", "e.inp:1:", "keyword line" },
    { "cload_outside_step", HEAD "*CLOAD\n1, 1, 1.\n", "e.inp:5:", "*CLOAD outside a *STEP" },
    { "model_data_inside_step", HEAD "*STEP\n*STATIC\n*NODE\n9, 0, 0, 0\n", "e.inp:7:", "inside a *STEP" },
    { "missing_end_step", HEAD "*STEP, NAME=s1\n*STATIC\n*CLOAD\n1, 1, 1.\n", "e.inp:5:", "step s1 has no *END STEP" },
    { "step_without_procedure", HEAD "*STEP\n*END STEP\n", "e.inp:6:", "has no procedure (*STATIC, *FREQUENCY, *DYNAMIC or *MODAL DYNAMIC)" },
    { "cload_bad_dof", HEAD "*STEP\n*STATIC\n*CLOAD\n1, 0, 1.\n*END STEP\n", "e.inp:8:4:", "the DOF must be 1..6" },
    { "boundary_unknown_type", HEAD "*BOUNDARY\n1, CLAMPED\n", "e.inp:6:4:", "ENCASTRE" },
    { "dload_unknown_type", BEAM "*STEP\n*STATIC\n*DLOAD\nb, CENTRIF, 10., 0, 0, 0, 0, 0, 1\n*END STEP\n", "e.inp:10:4:", "load type CENTRIF is not supported" },
    { "dload_grav_zero_direction", BEAM "*STEP\n*STATIC\n*DLOAD\n, GRAV, 9.81, 0, 0, 0\n*END STEP\n", "e.inp:10:", "direction is zero" },
    { "pressure_needs_target", BEAM "*STEP\n*STATIC\n*DLOAD\n, P, 10.\n*END STEP\n", "e.inp:10:", "needs an element" },
    { "frequency_without_count", HEAD "*STEP\n*FREQUENCY\n*END STEP\n", "e.inp:6:", "number of eigenvalues" },
    { "generate_none_defined", HEAD "*NSET, NSET=a, GENERATE\n10, 20\n", "e.inp:6:", "none of these nodes is defined" },
    { "generate_bad_increment", HEAD "*NSET, NSET=a, GENERATE\n1, 3, 0\n", "e.inp:6:", "increment must be positive" },
    { "t3d2_with_section", HEAD "*ELEMENT, TYPE=T3D2, ELSET=t\n1, 1, 2\n" MAT "*BEAM SECTION, ELSET=t, MATERIAL=steel, SECTION=CIRC\n0.01\n", "e.inp:10:", "truss elements are not supported" },
    { "cps_without_section", HEAD "*ELEMENT, TYPE=CPS3, ELSET=s\n1, 1, 2, 3\n", "e.inp:6:", "element 1 (CPS3) has no section" },
    { "include_missing_file", HEAD "*INCLUDE, INPUT=nowhere.inp\n", "e.inp:5:", "cannot open nowhere.inp" },
    { "element_needs_type", HEAD "*ELEMENT, ELSET=x\n1, 1, 2\n", "e.inp:5:", "needs TYPE=" },
    { "nset_needs_name", HEAD "*NSET\n1\n", "e.inp:5:", "*NSET needs NSET=" },
    { "material_needs_name", HEAD "*MATERIAL\n", "e.inp:5:", "needs NAME=" },
    { "material_defined_twice", HEAD MAT MAT, "e.inp:8:", "material steel is defined twice" },
    { "step_inside_step", HEAD "*STEP\n*STATIC\n*STEP\n", "e.inp:7:", "missing *END STEP" },
    { "two_procedures_in_step", HEAD "*STEP\n*STATIC\n*FREQUENCY\n5\n*END STEP\n", "e.inp:7:", "already has a procedure" },
    { "nlgeom_refused", HEAD "*STEP, NLGEOM=YES\n*STATIC\n*END STEP\n", "e.inp:5:", "only linear analysis" },
    { "boundary_op_new_refused", HEAD "*STEP\n*STATIC\n*BOUNDARY, OP=NEW\n1, 1\n*END STEP\n", "e.inp:7:", "OP=NEW is not supported" },
    { "boundary_last_below_first", HEAD "*BOUNDARY\n1, 4, 2\n", "e.inp:6:", "below the first" },
    { "boundary_dof_out_of_range", HEAD "*BOUNDARY\n1, 1, 11\n", "e.inp:6:7:", "1..6" },
    { "data_line_after_end_step", HEAD "*STEP\n*STATIC\n*END STEP\n1, 2\n", "e.inp:8:", "keyword line" },
    { "keyword_continuation_at_end", HEAD "*NSET, NSET=a,\n", "e.inp:5:", "does not continue" },
    { "element_continuation_missing", HEAD "*ELEMENT, TYPE=S4\n1, 1, 2,\n", "e.inp:6:", "continues" },
    { "shell_thickness_missing", BEAM MAT "*ELEMENT, TYPE=S3, ELSET=s\n2, 1, 2, 3\n*SHELL SECTION, ELSET=s, MATERIAL=steel\n*BOUNDARY\n1, 1\n", "e.inp:12:", "thickness" },
    { "shell_thickness_negative", HEAD "*ELEMENT, TYPE=S3, ELSET=s\n2, 1, 2, 3\n" MAT "*SHELL SECTION, ELSET=s, MATERIAL=steel\n-0.01\n", "e.inp:11:1:", "must be positive" },
    { "spring_on_non_springs", BEAM "*SPRING, ELSET=b\n\n1e3\n", "e.inp:7:", "not springs" },
    { "mass_on_beam", BEAM "*MASS, ELSET=b\n10.\n", "e.inp:7:", "*MASS cannot apply to element 1 of type B31" },
    { "element_id_not_positive", HEAD "*ELEMENT, TYPE=B31\n0, 1, 2\n", "e.inp:6:", "ids must be positive" },
    { "node_id_not_positive", "*NODE\n-3, 0, 0, 0\n", "e.inp:2:", "ids must be positive" },
    { "cload_empty_nset", HEAD "*NSET, NSET=none, GENERATE\n1, 1\n*NSET, NSET=e\n*STEP\n*STATIC\n*CLOAD\ne, 1, 1.\n*END STEP\n", "e.inp:11:1:", "node set e is empty" },
    { "nodal_normals_refused", "*NODE\n1, 0, 0, 0, 0, 0, 1\n", "e.inp:2:", "normal directions are not supported" },
    { "frequency_range_reversed", HEAD "*STEP\n*FREQUENCY\n5, 10., 2.\n*END STEP\n", "e.inp:7:", "not above the lowest" },
    { "dload_on_t3d2_element", HEAD "*ELEMENT, TYPE=T3D2\n7, 1, 2\n*STEP\n*STATIC\n*DLOAD\n7, P, 1.\n*END STEP\n", "e.inp:10:1:", "skipped T3D2" },
    { "boundary_after_end_step", HEAD "*STEP\n*STATIC\n*END STEP\n*BOUNDARY\n1, 1\n", "e.inp:8:", "after *END STEP" },
    { "node_after_end_step", HEAD "*STEP\n*STATIC\n*END STEP\n*NODE\n9, 0, 0, 0\n", "e.inp:8:", "after *END STEP" },
    { "springa_section_on_spring2", HEAD "*ELEMENT, TYPE=SPRING2, ELSET=s\n1, 1, 2\n*ELEMENT, TYPE=SPRINGA, ELSET=a\n2, 1, 3\n*ELSET, ELSET=both\na, s\n*SPRING, ELSET=both\n\n1e3\n",
      "e.inp:11:", "SPRING2 element 1 needs the DOFs" },
    { "generate_huge_range_none", HEAD "*NSET, NSET=a, GENERATE\n100, 2000000000, 1\n", "e.inp:6:", "none of these nodes" },
    { "boundary_empty_nset", HEAD "*NSET, NSET=e\n*BOUNDARY\ne, 1, 3\n", "e.inp:7:1:", "node set e is empty" },
    { "dload_elset_only_t3d2", HEAD "*ELEMENT, TYPE=T3D2, ELSET=edge\n7, 1, 2\n*STEP\n*STATIC\n*DLOAD\nedge, GRAV, 9.81, 0, 0, -1\n*END STEP\n", "e.inp:10:1:", "no elements that are read" },
    { "include_without_input", HEAD "*INCLUDE\n", "e.inp:5:", "needs INPUT=" },
    /* transient keywords (fem_inp_dyn.c) */
    { "amplitude_needs_name", HEAD "*AMPLITUDE\n0., 0.\n", "e.inp:5:", "*AMPLITUDE needs NAME=" },
    { "amplitude_bad_number", HEAD "*AMPLITUDE, NAME=a\n0., 0., 1.x, 1.\n", "e.inp:6:9:", "expected a time, found '1.x'" },
    { "amplitude_times_not_increasing", HEAD "*AMPLITUDE, NAME=a\n0., 0., 1., 1.\n1., 2.\n", "e.inp:7:1:", "times must increase, found 1 after 1" },
    { "amplitude_values_not_in_pairs", HEAD "*AMPLITUDE, NAME=a\n0., 0., 1.\n", "e.inp:6:", "pairs time, amplitude" },
    { "amplitude_more_than_four_pairs", HEAD "*AMPLITUDE, NAME=a\n0,0, 1,1, 2,2, 3,3, 4,4\n", "e.inp:6:", "at most four pairs a line" },
    { "amplitude_without_points", HEAD "*AMPLITUDE, NAME=a\n*STEP\n", "e.inp:5:", "has no points" },
    { "amplitude_defined_twice", HEAD AMP AMP, "e.inp:7:", "amplitude a defined twice" },
    { "amplitude_smooth_step_refused", HEAD "*AMPLITUDE, NAME=a, DEFINITION=SMOOTH STEP\n0., 0., 1., 1.\n", "e.inp:5:", "DEFINITION=SMOOTH STEP is not supported" },
    { "amplitude_value_absolute_refused", HEAD "*AMPLITUDE, NAME=a, VALUE=ABSOLUTE\n0., 0., 1., 1.\n", "e.inp:5:", "VALUE=ABSOLUTE is not supported" },
    { "amplitude_time_bad_value", HEAD "*AMPLITUDE, NAME=a, TIME=WALL CLOCK\n0., 0.\n", "e.inp:5:", "TIME=WALL CLOCK: expected STEP TIME or TOTAL TIME" },
    { "amplitude_smoothing_refused", HEAD "*AMPLITUDE, NAME=a, SMOOTH=0.25\n0., 0.\n", "e.inp:5:", "SMOOTH=0.25 is not supported" },
    { "amplitude_spaced_needs_interval", HEAD "*AMPLITUDE, NAME=a, DEFINITION=EQUALLY SPACED\n0., 1.\n", "e.inp:5:", "needs FIXED INTERVAL=" },
    { "amplitude_total_time_after_static", HEAD "*AMPLITUDE, NAME=tt, TIME=TOTAL TIME\n0., 0., 1., 1.\n*STEP\n*STATIC\n*END STEP\n"
      "*STEP\n*DYNAMIC, DIRECT\n0.01, 1.\n*CLOAD, AMPLITUDE=tt\n1, 3, 1.\n*END STEP\n", "e.inp:13:", "TIME=TOTAL TIME, and step Step-1 (line 7)" },
    { "dynamic_alpha_out_of_range", HEAD "*STEP\n*DYNAMIC, DIRECT, ALPHA=-0.5\n0.01, 1.\n*END STEP\n", "e.inp:6:", "ALPHA=-0.5: HHT's alpha must lie in [-1/3, 0]" },
    { "dynamic_alpha_positive", HEAD "*STEP\n*DYNAMIC, ALPHA=0.1\n0.01, 1.\n*END STEP\n", "e.inp:6:", "must lie in [-1/3, 0]" },
    { "dynamic_alpha_not_a_number", HEAD "*STEP\n*DYNAMIC, ALPHA=small\n0.01, 1.\n*END STEP\n", "e.inp:6:", "ALPHA= expects a number, found 'small'" },
    { "dynamic_without_data_line", HEAD "*STEP\n*DYNAMIC, DIRECT\n*END STEP\n", "e.inp:6:", "time increment and the time period" },
    { "dynamic_increment_not_positive", HEAD "*STEP\n*DYNAMIC, DIRECT\n0., 1.\n*END STEP\n", "e.inp:7:1:", "time increment must be positive" },
    { "dynamic_increment_bad_number", HEAD "*STEP\n*DYNAMIC, DIRECT\n1e-3, one\n*END STEP\n", "e.inp:7:7:", "expected the time period, found 'one'" },
    { "dynamic_increment_beyond_period", HEAD "*STEP\n*DYNAMIC, DIRECT\n2., 1.\n*END STEP\n", "e.inp:7:1:", "exceeds the time period" },
    { "dynamic_two_data_lines", HEAD "*STEP\n*DYNAMIC, DIRECT\n0.01, 1.\n0.01, 1.\n*END STEP\n", "e.inp:8:", "takes one data line" },
    { "dynamic_explicit_refused", HEAD "*STEP\n*DYNAMIC, EXPLICIT\n0.01, 1.\n*END STEP\n", "e.inp:6:", "only implicit direct integration" },
    { "dynamic_application_refused", HEAD "*STEP\n*DYNAMIC, APPLICATION=QUASI-STATIC\n0.01, 1.\n*END STEP\n", "e.inp:6:", "APPLICATION=QUASI-STATIC is not supported" },
    { "dynamic_step_ramp_refused", HEAD "*STEP, AMPLITUDE=RAMP\n*DYNAMIC, DIRECT\n0.01, 1.\n*END STEP\n", "e.inp:6:", "AMPLITUDE=RAMP is not supported" },
    { "step_amplitude_bad_value", HEAD "*STEP, AMPLITUDE=SINE\n*STATIC\n*END STEP\n", "e.inp:5:", "AMPLITUDE=SINE: expected RAMP or STEP" },
    { "modal_dynamic_steady_state_refused", HEAD "*STEP\n*MODAL DYNAMIC, STEADY STATE\n0.01, 0.01\n*END STEP\n", "e.inp:6:", "STEADY STATE is not supported" },
    { "modal_dynamic_period_not_positive", HEAD "*STEP\n*MODAL DYNAMIC\n0.01, -1.\n*END STEP\n", "e.inp:7:7:", "time period must be positive" },
    { "modal_damping_outside_step", HEAD "*MODAL DAMPING\n1, 5, 0.02\n", "e.inp:5:", "*MODAL DAMPING outside a *STEP" },
    { "modal_damping_mode_zero", HEAD "*STEP\n*MODAL DYNAMIC\n0.01, 1.\n*MODAL DAMPING\n0, 5, 0.02\n*END STEP\n", "e.inp:9:1:", "mode numbers start at 1" },
    { "modal_damping_last_below_first", HEAD "*STEP\n*MODAL DYNAMIC\n0.01, 1.\n*MODAL DAMPING\n5, 2, 0.02\n*END STEP\n", "e.inp:9:4:", "the last mode 2 is below the first 5" },
    { "modal_damping_negative_ratio", HEAD "*STEP\n*MODAL DYNAMIC\n0.01, 1.\n*MODAL DAMPING\n1, 2, -0.02\n*END STEP\n", "e.inp:9:7:", "must not be negative" },
    { "modal_damping_bad_number", HEAD "*STEP\n*MODAL DYNAMIC\n0.01, 1.\n*MODAL DAMPING\n1, 2, 2%\n*END STEP\n", "e.inp:9:7:", "expected the damping ratio, found '2%'" },
    { "modal_damping_without_lines", HEAD "*STEP\n*MODAL DYNAMIC\n0.01, 1.\n*MODAL DAMPING\n*END STEP\n", "e.inp:8:", "expected data lines" },
    { "modal_damping_rayleigh_two_lines", HEAD "*STEP\n*MODAL DYNAMIC\n0.01, 1.\n*MODAL DAMPING, RAYLEIGH\n,, 0.1, 1e-4\n,, 0.2, 1e-4\n*END STEP\n", "e.inp:10:", "takes one data line" },
    { "modal_damping_rayleigh_no_values", HEAD "*STEP\n*MODAL DYNAMIC\n0.01, 1.\n*MODAL DAMPING, RAYLEIGH\n1, 20\n*END STEP\n", "e.inp:9:", "too few values" },
    { "modal_damping_frequency_range_refused", HEAD "*STEP\n*MODAL DYNAMIC\n0.01, 1.\n*MODAL DAMPING, DEFINITION=FREQUENCY RANGE\n1., 10., 0.02\n*END STEP\n", "e.inp:8:", "DEFINITION=FREQUENCY RANGE is not supported" },
    { "damping_outside_material", HEAD "*DAMPING, ALPHA=1.\n", "e.inp:5:", "*DAMPING must follow a *MATERIAL" },
    { "damping_structural_refused", HEAD MAT "*DAMPING, STRUCTURAL=0.03\n", "e.inp:8:", "STRUCTURAL= (hysteretic" },
    { "damping_without_values", HEAD MAT "*DAMPING\n", "e.inp:8:", "needs ALPHA= and/or BETA=" },
    { "damping_bad_number", HEAD MAT "*DAMPING, ALPHA=1.2.3\n", "e.inp:8:", "ALPHA= expects a number, found '1.2.3'" },
    { "damping_negative", HEAD MAT "*DAMPING, BETA=-1e-4\n", "e.inp:8:", "must not be negative" },
    { "damping_twice", HEAD MAT "*DAMPING, ALPHA=1.\n*DAMPING, BETA=1e-4\n", "e.inp:9:", "material steel has *DAMPING twice" },
    { "cload_unknown_amplitude", DYN "*CLOAD, AMPLITUDE=lift\n1, 3, 1.\n*END STEP\n", "e.inp:8:", "unknown amplitude lift" },
    { "cload_amplitude_in_static_step", HEAD AMP "*STEP\n*STATIC\n*CLOAD, AMPLITUDE=a\n1, 3, 1.\n*END STEP\n", "e.inp:9:", "AMPLITUDE=a in a *STATIC step" },
    { "cload_amplitude_before_procedure", HEAD AMP "*STEP\n*CLOAD, AMPLITUDE=a\n1, 3, 1.\n*DYNAMIC\n0.1, 1.\n*END STEP\n", "e.inp:8:", "before the step's procedure" },
    { "cload_amplitude_without_name", DYN "*CLOAD, AMPLITUDE=\n1, 3, 1.\n*END STEP\n", "e.inp:8:", "AMPLITUDE= needs the name" },
    { "boundary_amplitude_in_model_data", HEAD AMP "*BOUNDARY, AMPLITUDE=a\n1, 3, 3, 0.01\n", "e.inp:7:", "outside a *STEP" },
    { "boundary_amplitude_unknown", DYN "*BOUNDARY, AMPLITUDE=base\n1, 3, 3, 0.01\n*END STEP\n", "e.inp:8:", "unknown amplitude base" },
    { "boundary_velocity_refused", DYN "*BOUNDARY, TYPE=VELOCITY\n1, 3, 3, 0.01\n*END STEP\n", "e.inp:8:", "only TYPE=DISPLACEMENT" },
    { "node_print_unknown_set", DYN "*NODE PRINT, NSET=tip\nU\n*END STEP\n", "e.inp:8:", "node set tip is not defined" },
    { "node_output_bad_frequency", HEAD "*NSET, NSET=tip\n3\n*STEP\n*DYNAMIC, DIRECT\n0.01, 1.\n*NODE OUTPUT, NSET=tip, FREQUENCY=-2\nU\n*END STEP\n", "e.inp:10:", "FREQUENCY=-2: expected a whole number" },
};

static void run_case(const err_case *c)
{
    fem_model *m = NULL;
    fh_error err = { 0 };
    int rc = fem_inp_read_string(c->deck, "e.inp", NULL, &m, &err);
    int ok = rc == FH_EXIT_BADINPUT && err.code == FH_EXIT_BADINPUT && !m && strstr(err.msg, c->where) == err.msg && strstr(err.msg, c->what);
    test_check(ok, c->name, "rc %d: %s", rc, err.msg);
    fem_model_free(m);
}

/* Errors in files: the message names the file the error is in, relative as opened. */
static void file_case(const char *name, const char *path, const char *where, const char *what)
{
    fem_model *m = NULL;
    fh_error err = { 0 };
    int rc = fem_inp_read(path, NULL, &m, &err);
    int ok = rc == FH_EXIT_BADINPUT && !m && strstr(err.msg, where) == err.msg && strstr(err.msg, what);
    test_check(ok, name, "rc %d: %s", rc, err.msg);
    fem_model_free(m);
}

int main(void)
{
    test_plan((int)(sizeof cases / sizeof *cases) + 4);   /* a check per case, then 4 file cases */
    for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) run_case(&cases[i]);
    file_case("include_missing_file_on_disk", "tests/data/inp/missing_include.inp", "tests/data/inp/missing_include.inp:3:", "no_such_file.inp");
    file_case("include_recursion", "tests/data/inp/recursive_a.inp", "tests/data/inp/recursive_b.inp:3:", "include recursion");
    file_case("error_in_included_file_names_it", "tests/data/inp/bad_in_include.inp", "tests/data/inp/include/bad_nodes.inp:3:", "found 'zero'");
    file_case("top_file_missing", "tests/data/inp/not_there.inp", "cannot open tests/data/inp/not_there.inp", "No such file");
    return test_summary();
}
