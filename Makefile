# fehybrid build. `make` builds bin/fehybrid; `make run` runs the whole study (MESH=full: on the full mesh); `make test`
# runs every test; `make bench` prints the benchmarks; `make test SAN=1` runs the tests
# under AddressSanitizer + UndefinedBehaviorSanitizer (in a build folder of its own), and
# `make test SAN=ub` under UndefinedBehaviorSanitizer alone, optimised. TEST_SCRIPTS="a.sh
# b.sh" runs those scripts of tests/ beside every compiled test, in place of all of them, and
# TEST_LEAVE_OUT="c.sh" leaves those out.
# System packages are installed by scripts/install-deps.sh, only when missing.
# `make MPI=1` builds build-mpi/fehybrid with mpicc against Debian's OpenMPI build of MUMPS
# (-DFH_MPI=1): run it under mpirun and the factorisations spread over the ranks
# (docs/mpi.md). The default build is serial and needs no MPI.

CC      ?= gcc
SAN     ?= 0
MPI     ?= 0
ifeq ($(MPI),1)
CC       = mpicc
BUILD   ?= build-mpi$(if $(filter 1,$(SAN)),-san)
MPIFLAGS = -DFH_MPI=1
MUMPSLIBS = -ldmumps -lmumps_common -lpord
else
MPIFLAGS =
MUMPSLIBS = -ldmumps_seq -lmumps_common_seq -lmpiseq_seq -lpord_seq
endif
ifeq ($(SAN),1)
BUILD   ?= build-san
SANFLAGS = -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
OPT      = -O1 -g
else ifeq ($(SAN),ub)
# UndefinedBehaviorSanitizer alone, optimised: it costs little, so the whole suite can run
# under it where ASan's several-fold slowdown would not fit CI's time.
BUILD   ?= build-ub
SANFLAGS = -fsanitize=undefined -fno-sanitize-recover=undefined
OPT      = -O2 -g
else
BUILD   ?= build
SANFLAGS =
OPT      = -O2 -g
endif

# `make SIMD=0` builds with every SIMD kernel of our own turned off at run time (util/cpu.h:
# the C kernels everywhere, the others still compiled); CI runs the suite so. Use its own BUILD.
SIMD    ?= 1
SIMDFLAGS = $(if $(filter 0,$(SIMD)),-DFH_SIMD_OFF)
CPPFLAGS += -Isrc -I/usr/include/suitesparse -MMD -MP $(MPIFLAGS) $(SIMDFLAGS)
CFLAGS   += -std=c11 -D_POSIX_C_SOURCE=200809L $(OPT) -Wall -Wextra -Werror $(SANFLAGS)
LDFLAGS  += $(SANFLAGS)
LDLIBS    = -lcholmod -lsuitesparseconfig $(MUMPSLIBS) -llapacke -llapack -lopenblas -lfftw3 -lsqlite3 -lm
TESTLIBS  = -larpack
ifeq ($(MPI),1)
# libmpiseq_seq (MUMPS's sequential stand-in) defines MPI_Init, MPI_Comm_rank and
# MPI_Finalize too: OpenMPI's library goes first so that the sweep gets the real ones.
LDLIBS   := -lmpi $(LDLIBS)
endif

FH_VERSION := $(shell git describe --always --dirty --tags 2>/dev/null)
$(BUILD)/src/util/version.o: CPPFLAGS += -DFH_VERSION_STRING='"$(FH_VERSION)"'
$(BUILD)/src/util/version.o: $(shell mkdir -p $(BUILD); echo '$(FH_VERSION)' | cmp -s - $(BUILD)/version.txt || echo '$(FH_VERSION)' >$(BUILD)/version.txt; echo $(BUILD)/version.txt)

LIB_SRC  := $(filter-out src/cli/main.c,$(shell find src -name '*.c' | sort))
LIB_OBJ  := $(LIB_SRC:%.c=$(BUILD)/%.o)
TEST_SRC := $(wildcard tests/test_*.c)
TEST_BIN := $(TEST_SRC:tests/%.c=$(BUILD)/tests/%)
BENCH_SRC := $(wildcard bench/bench_*.c)
BENCH_BIN := $(BENCH_SRC:bench/%.c=$(BUILD)/bench/%)
DEPS_STAMP := $(BUILD)/.deps-$(if $(filter 1,$(MPI)),mpi,run)
TEST_DEPS_STAMP := $(BUILD)/.deps-test
EXE      := $(BUILD)/fehybrid

.PHONY: all deps run test bench clean meshes
all: bin/fehybrid

deps: $(DEPS_STAMP)
$(DEPS_STAMP) $(TEST_DEPS_STAMP): $(BUILD)/.deps-%: scripts/install-deps.sh
	@mkdir -p $(BUILD)
	@bash scripts/install-deps.sh $*
	@touch $@

$(BUILD)/%.o: %.c | $(DEPS_STAMP)
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) $(CFLAGS) -c $< -o $@

$(BUILD)/libfehybrid.a: $(LIB_OBJ)
	@rm -f $@
	ar rcs $@ $^

$(EXE): $(BUILD)/src/cli/main.o $(BUILD)/libfehybrid.a
	$(CC) $(LDFLAGS) $^ $(LDLIBS) -o $@

bin/fehybrid: $(EXE)
	@mkdir -p bin
	@if [ "$(SAN)" != 1 ] && [ "$(MPI)" != 1 ]; then cp $(EXE) $@; fi

$(BUILD)/tests/%: tests/%.c $(BUILD)/libfehybrid.a tests/testlib.h | $(TEST_DEPS_STAMP)
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) -Itests $(CFLAGS) $< $(BUILD)/libfehybrid.a $(LDFLAGS) $(LDLIBS) $(TESTLIBS) -o $@

$(BUILD)/bench/%: bench/%.c $(BUILD)/libfehybrid.a | $(DEPS_STAMP)
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) $(CFLAGS) $< $(BUILD)/libfehybrid.a $(LDFLAGS) $(LDLIBS) -o $@

MESHES := meshes/bridge_medium.inp meshes/bridge_full.inp
meshes: $(MESHES)
meshes/bridge_medium.inp: $(EXE)
	$(EXE) mesh bridge --preset medium -o $@
meshes/bridge_full.inp: $(EXE)
	$(EXE) mesh bridge --preset full -o $@

# `make run`: the whole study of cases/case_loose.toml into out/case_loose (report.html
# included); `make run MESH=full` (or medium) builds meshes/bridge_MESH.inp first and runs
# the same case on it (into out/case_loose_MESH) by --set structure.mesh.
MESH ?= coarse
ifeq ($(filter $(MESH),coarse medium full),)
$(error MESH=$(MESH): coarse, medium or full)
endif
ifeq ($(MESH),coarse)
RUN_MESH :=
RUN_OPTS := -o out/case_loose
else
RUN_MESH := meshes/bridge_$(MESH).inp
RUN_OPTS := -o out/case_loose_$(MESH) --set 'structure.mesh="../meshes/bridge_$(MESH).inp"' \
            $(if $(filter full,$(MESH)),--set 'transient.method="modal"')
endif
run: bin/fehybrid $(RUN_MESH)
	$(EXE) cases/case_loose.toml $(RUN_OPTS)

# tests run TEST_JOBS at a time (tests/run.sh -j); one per processor by default
TEST_JOBS ?= $(shell nproc 2>/dev/null || echo 1)
TEST_SCRIPTS ?=
TEST_LEAVE_OUT ?=
test: $(EXE) $(TEST_BIN) | $(TEST_DEPS_STAMP)
	@FEHYBRID=$(abspath $(EXE)) BUILD=$(BUILD) TESTS_SCRIPTS="$(TEST_SCRIPTS)" TESTS_LEAVE_OUT="$(TEST_LEAVE_OUT)" bash tests/run.sh -j $(TEST_JOBS) $(TEST_BIN)

# BENCH_GIRDER_BIG=1 adds bench/bench_girder_big.sh's hour-long run of the 6-million-equation
# girder deck (out of core, docs/ooc.md); without it that script only says it was skipped.
BENCH_GIRDER_BIG ?= 0
bench: $(EXE) $(BENCH_BIN)
	@for b in $(BENCH_BIN); do $$b || exit 1; done
	@for s in bench/bench_*.sh; do BENCH_GIRDER_BIG=$(BENCH_GIRDER_BIG) BENCH_PREDICT=$(BUILD)/bench/bench_ooc_predict \
	  bash $$s $(EXE) || exit 1; done

clean:
	rm -rf build build-san build-ub build-clang build-san-clang build-ub-clang build-mpi build-mpi-san bin out tests/out

-include $(LIB_OBJ:.o=.d) $(BUILD)/src/cli/main.d $(TEST_BIN:=.d) $(BENCH_BIN:=.d)

# Fuzzing: libFuzzer targets in fuzz/, built with clang (installed by the
# script when missing) with ASan + UBSan in build-fuzz/, each run FUZZ_SECONDS from a seed
# corpus of our own files (scripts/fuzz.sh); findings go to build-fuzz/findings/.
FUZZ_SECONDS ?= 200
.PHONY: fuzz
fuzz:
	@bash scripts/fuzz.sh $(FUZZ_SECONDS)
