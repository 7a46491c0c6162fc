# vibopt: plain GNU Makefile. Every dependency comes through pkg-config.
# the version is written once, in include/vibopt/status.h (VIBOPT_VERSION_MAJOR/MINOR/PATCH)
VERSION_PART = $(shell sed -n 's/^\#define VIBOPT_VERSION_$(1) \([0-9][0-9]*\)$$/\1/p' include/vibopt/status.h)
VERSION     := $(call VERSION_PART,MAJOR).$(call VERSION_PART,MINOR).$(call VERSION_PART,PATCH)
PREFIX      ?= /usr/local
DESTDIR     ?=
PKG_CONFIG  ?= pkg-config
CC          ?= cc
CLANG       ?= clang

# libvibopt (analysis) needs no PLplot; libvibopt-report (report, plots, study) adds it
CORE_PKGS   := nlopt lapacke openblas libfyaml gsl
LIB_PKGS    := $(CORE_PKGS) plplot
TEST_PKGS   := cmocka
DEBIAN_PKGS := pkg-config libnlopt-dev liblapacke-dev libopenblas-dev libfyaml-dev \
               libcmocka-dev libplplot-dev plplot-driver-cairo valgrind \
               python3 man-db libsundials-dev libgsl-dev libopenmpi-dev openmpi-bin \
               clang libclang-rt-14-dev calculix-ccx
# SUNDIALS ships no pkg-config file: its libraries by name (CVODE, dense matrix and solver)
SUNDIALS_LIBS := -lsundials_cvode -lsundials_sunlinsoldense -lsundials_sunmatrixdense \
                 -lsundials_nvecserial
# the documentation's tests: the results schema (jsonschema), the examples' keys (yaml)
DEBIAN_PKGS += python3-jsonschema python3-yaml
# the Python module (make python): the headers, numpy's C API and pytest for its tests
DEBIAN_PKGS += python3-dev python3-numpy python3-pytest

WARN     := -std=c11 -Wall -Wextra -Wpedantic -Wshadow -Wstrict-prototypes \
            -Wmissing-prototypes -Wconversion
CPPFLAGS_ALL = -D_POSIX_C_SOURCE=200809L -DVIBOPT_BUILD \
               -Iinclude -Isrc $(shell $(PKG_CONFIG) --cflags $(LIB_PKGS)) \
               $(if $(MVEC),-DVO_HAVE_MVEC)
OPT      ?= -O2 -g
VIS      := -fvisibility=hidden
# The library reads errno after no math function, so sqrt and friends need not set it: GCC
# then emits the bare instruction instead of a test and a call after every square root
# (a tenth of a small harmonic sweep's mount outputs). The numbers are the same.
MATH     := -fno-math-errno
# glibc's vector math library (libmvec, part of libc6-dev; its two-lane atan2 since glibc
# 2.35 on x86-64): the small harmonic sweeps' phases two at a time (solve/harmonic_phases.c).
# Where the probe does not link, they are computed one at a time with carg.
MVEC_PROBE := '\043include <emmintrin.h>\n__m128d _ZGVbN2vv_atan2(__m128d, __m128d);\nint main(void) { return (int)_mm_cvtsd_f64(_ZGVbN2vv_atan2(_mm_set1_pd(0), _mm_set1_pd(1))); }\n'
MVEC     := $(shell printf $(MVEC_PROBE) | $(CC) -x c - -o /dev/null -lmvec 2>/dev/null && echo -lmvec)
LIBS     = $(shell $(PKG_CONFIG) --libs $(LIB_PKGS)) $(SUNDIALS_LIBS) -lpthread $(MVEC) -lm
CORE_LIBS = $(shell $(PKG_CONFIG) --libs $(CORE_PKGS)) $(SUNDIALS_LIBS) -lpthread $(MVEC) -lm
TLIBS    = $(shell $(PKG_CONFIG) --libs $(TEST_PKGS))
SAN      := -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined

# library stages in pipeline order (each uses only those before it; tests/tools/layering.py checks)
STAGES   := core model solve design output report run study
# the stages of libvibopt-report (the rest is libvibopt); a stage listed here but not in
# STAGES (or the other way round) is simply absent
REPORT_STAGES := report run study
# a *_source.c is a body written once and included by small translation units (style.md), not
# one itself
STAGE_SRC = $(filter-out %_source.c,$(wildcard $(foreach d,$(1),src/$(d)/*.c)))
LIB_SRC  := $(call STAGE_SRC,$(STAGES))
CORE_SRC := $(call STAGE_SRC,$(filter-out $(REPORT_STAGES),$(STAGES)))
REP_SRC  := $(call STAGE_SRC,$(filter $(REPORT_STAGES),$(STAGES)))
# src/cli/mpi.c is vibopt-mpi's alone (make mpi): the library and vibopt know no MPI
CLI_SRC  := $(filter-out src/cli/mpi.c,$(wildcard src/cli/*.c))
TEST_SRC := $(wildcard tests/test_*.c)
BENCH_SRC:= $(wildcard tests/bench/*.c)
# headers of the tests, bench and fuzz targets (the library's come from -MMD)
HDRS     := $(wildcard include/*.h include/vibopt/*.h tests/*.h tests/fuzz/*.h tests/bench/*.h)
DEPFLAGS  = -MMD -MP

B        := build
LIB_OBJ  := $(LIB_SRC:src/%.c=$(B)/obj/%.o)
ALIB_OBJ := $(LIB_SRC:src/%.c=$(B)/asan/%.o)
CORE_OBJ := $(CORE_SRC:src/%.c=$(B)/obj/%.o)
REP_OBJ  := $(REP_SRC:src/%.c=$(B)/obj/%.o)
CORE_PIC := $(CORE_SRC:src/%.c=$(B)/shared/%.o)
REP_PIC  := $(REP_SRC:src/%.c=$(B)/shared/%.o)
# shared libraries: real name, SONAME (the ABI number), link name
SOMAJOR  := 0
SO_CORE  := libvibopt.so.$(VERSION)
SO_REP   := libvibopt-report.so.$(VERSION)
STATIC_LIBS := libvibopt-report.a libvibopt.a
SHARED_LIBS := $(SO_CORE) libvibopt.so.$(SOMAJOR) libvibopt.so \
               $(SO_REP) libvibopt-report.so.$(SOMAJOR) libvibopt-report.so
# the manual pages by section; vibopt-internals(7) is built (its map of the sources is
# generated from each file's first comment, so that it cannot miss a file)
MAN1     := src/cli/vibopt.1
MAN3     := src/cli/libvibopt.3 src/cli/vibopt-python.3
MAN5     := src/cli/vibopt-problem.5 src/cli/vibopt-results.5
MAN7     := $(B)/man/vibopt-internals.7
MANPAGES := $(MAN1) $(MAN3) $(MAN5) $(MAN7)
SCHEMA   := src/cli/vibopt-results.schema.json
CLI_OBJ  := $(CLI_SRC:src/cli/%.c=$(B)/obj/cli/%.o)
TESTS    := $(TEST_SRC:tests/%.c=$(B)/tests/%)
ATESTS   := $(TEST_SRC:tests/%.c=$(B)/asan-tests/%)


.PHONY: all libs demo check install uninstall clean deps bench fuzz _demo _check _bench tests mpi \
        variants
.DEFAULT_GOAL := all

all: vibopt libs man

.PHONY: man
man: $(MAN7)

SRC_FILES := $(wildcard include/*.h include/vibopt/*.h src/*/*.c src/*/*.h)

$(B)/man/vibopt-internals.7: src/cli/vibopt-internals.7.in tests/tools/srcmap.sh $(SRC_FILES)
	@mkdir -p $(dir $@)
	sh tests/tools/srcmap.sh > $@.map || :   # a file without its comment: tests/cli/doc.sh fails
	awk 'FNR == NR { map = map $$0 "\n"; next } /^\.\\" @MAP@$$/ { printf "%s", map; next } { print }' \
	  $@.map $< > $@.tmp && rm -f $@.map && mv $@.tmp $@

libs: $(STATIC_LIBS) $(SHARED_LIBS) vibopt.pc vibopt-report.pc

# the version, as include/vibopt/status.h writes it (tests/cli/version.sh)
.PHONY: print-version
print-version:
	@echo $(VERSION)

# --- setup ---------------------------------------------------------------
# deps: install the missing Debian packages when root, otherwise say what to install.
deps:
	@missing=""; \
	command -v $(PKG_CONFIG) >/dev/null 2>&1 || missing="pkg-config"; \
	for p in $(LIB_PKGS) $(TEST_PKGS); do \
	  $(PKG_CONFIG) --exists $$p 2>/dev/null || missing="$$missing $$p"; done; \
	command -v valgrind >/dev/null 2>&1 || missing="$$missing valgrind"; \
	command -v python3 >/dev/null 2>&1 || missing="$$missing python3"; \
	python3 -c 'import jsonschema' >/dev/null 2>&1 || missing="$$missing python3-jsonschema"; \
	python3 -c 'import yaml' >/dev/null 2>&1 || missing="$$missing python3-yaml"; \
	[ -f "$$($(PYTHON) -c 'import sysconfig; print(sysconfig.get_config_var("INCLUDEPY"))' 2>/dev/null)/Python.h" ] || \
	  missing="$$missing python3-dev"; \
	$(PYTHON) -c 'import numpy' >/dev/null 2>&1 || missing="$$missing python3-numpy"; \
	$(PYTHON) -c 'import pytest' >/dev/null 2>&1 || missing="$$missing python3-pytest"; \
	command -v man >/dev/null 2>&1 || missing="$$missing man-db"; \
	command -v ccx >/dev/null 2>&1 || missing="$$missing calculix-ccx"; \
	command -v $(CLANG) >/dev/null 2>&1 || missing="$$missing clang"; \
	[ -f /usr/include/cvode/cvode.h ] && [ -f /usr/include/sunmatrix/sunmatrix_dense.h ] || \
	  missing="$$missing libsundials-dev"; \
	command -v mpicc >/dev/null 2>&1 && command -v mpirun >/dev/null 2>&1 || \
	  missing="$$missing openmpi"; \
	ls /usr/lib/*/plplot*/driversd/cairo.so >/dev/null 2>&1 || \
	  ls /usr/lib/*/plplot*/drivers/cairo.so >/dev/null 2>&1 || missing="$$missing plplot-cairo"; \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" = 0 ]; then \
	    echo "deps: installing Debian packages (missing:$$missing)"; \
	    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y \
	      --no-install-recommends $(DEBIAN_PKGS) || exit 1; \
	  else \
	    echo "deps: missing$$missing; as root run:"; \
	    echo "  apt-get install -y --no-install-recommends $(DEBIAN_PKGS)"; exit 1; \
	  fi; \
	fi

# --- library and command ---------------------------------------------------
$(B)/obj/%.o: src/%.c
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS_ALL) $(DEPFLAGS) $(WARN) $(OPT) $(MATH) $(VIS) $(CFLAGS) -c $< -o $@

$(B)/asan/%.o: src/%.c
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS_ALL) $(DEPFLAGS) $(WARN) -O1 -g $(MATH) $(SAN) $(CFLAGS) -c $< -o $@

# The shared libraries' objects keep every global symbol visible to the link (what they export
# is the version scripts' choice, below); no other library can interpose on them.
$(B)/shared/%.o: src/%.c
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS_ALL) $(DEPFLAGS) $(WARN) $(OPT) $(MATH) -fno-semantic-interposition -fPIC $(CFLAGS) -c $< -o $@

-include $(LIB_OBJ:.o=.d) $(ALIB_OBJ:.o=.d) $(CLI_OBJ:.o=.d) $(CORE_PIC:.o=.d) $(REP_PIC:.o=.d)

libvibopt.a: $(CORE_OBJ)
	rm -f $@ && ar rcs $@ $^

libvibopt-report.a: $(REP_OBJ)
	rm -f $@ && ar rcs $@ $^

$(B)/libvibopt-asan.a: $(ALIB_OBJ)
	rm -f $@ && ar rcs $@ $^

# What libvibopt.so exports: the API (vibopt_*) and, privately, exactly the internal vo_
# functions libvibopt-report.so calls (the report stages use internal functions of the lower
# stages; libvibopt(3), PRIVATE SYMBOLS): the vo_ symbols the report objects leave undefined
# that the core objects define. Everything else is local.
$(B)/libvibopt.ver: $(CORE_PIC) $(REP_PIC)
	@mkdir -p $(dir $@)
	nm -u $(REP_PIC) | awk 'NF == 2 && $$2 ~ /^vo_/ {print $$2}' | LC_ALL=C sort -u > $@.need
	nm -g --defined-only $(CORE_PIC) | awk 'NF == 3 && $$3 ~ /^vo_/ {print $$3}' | LC_ALL=C sort -u > $@.have
	{ printf '{\n  global:\n    vibopt_*;\n'; LC_ALL=C comm -12 $@.need $@.have | sed 's/.*/    &;/'; \
	  printf '  local:\n    *;\n};\n'; } > $@.tmp
	rm -f $@.need $@.have
	mv $@.tmp $@

# libvibopt-report.so exports the API alone
$(B)/libvibopt-report.ver:
	@mkdir -p $(dir $@)
	printf '{\n  global:\n    vibopt_*;\n  local:\n    *;\n};\n' > $@

$(SO_CORE): $(CORE_PIC) $(B)/libvibopt.ver
	$(CC) -shared $(OPT) $(LDFLAGS) -Wl,-soname,libvibopt.so.$(SOMAJOR) \
	  -Wl,--version-script,$(B)/libvibopt.ver -o $@ $(CORE_PIC) $(CORE_LIBS)

# libvibopt-report.so needs libvibopt.so (NEEDED libvibopt.so.0) and carries no copy of it;
# -z defs: every symbol it uses is found at link time
$(SO_REP): $(REP_PIC) $(SO_CORE) $(B)/libvibopt-report.ver
	$(CC) -shared $(OPT) $(LDFLAGS) -Wl,-soname,libvibopt-report.so.$(SOMAJOR) -Wl,-z,defs \
	  -Wl,--version-script,$(B)/libvibopt-report.ver -o $@ $(REP_PIC) $(SO_CORE) $(LIBS)

libvibopt.so.$(SOMAJOR) libvibopt.so: $(SO_CORE)
	ln -sf $(SO_CORE) $@

libvibopt-report.so.$(SOMAJOR) libvibopt-report.so: $(SO_REP)
	ln -sf $(SO_REP) $@

vibopt: $(CLI_OBJ) $(STATIC_LIBS)
	$(CC) $(OPT) $(LDFLAGS) -o $@ $(CLI_OBJ) $(STATIC_LIBS) $(LIBS)

# vibopt-mpi: the same command built with mpicc, its distributor in src/cli/mpi.c (README,
# "On a cluster"); the libraries are the ones vibopt links, without MPI.
MPICC    ?= mpicc
MPI_OBJ  := $(B)/mpi/cli/main.o $(B)/mpi/cli/mpi.o $(B)/mpi/cli/xerbla.o

$(B)/mpi/cli/%.o: src/cli/%.c
	@mkdir -p $(dir $@)
	$(MPICC) $(CPPFLAGS_ALL) -DVIBOPT_MPI $(DEPFLAGS) $(WARN) $(OPT) $(MATH) $(VIS) $(CFLAGS) -c $< -o $@

-include $(MPI_OBJ:.o=.d)

# linked beside and renamed into place: tests/cli/doe.sh runs ./vibopt-mpi when it is there,
# in another lane than mpi.sh's `make mpi`, and must never meet a half-written one
vibopt-mpi: $(MPI_OBJ) $(STATIC_LIBS)
	$(MPICC) $(OPT) $(LDFLAGS) -o $@.tmp $(MPI_OBJ) $(STATIC_LIBS) $(LIBS)
	mv -f $@.tmp $@

mpi: deps
	@$(MAKE) --no-print-directory -j$(JOBS) vibopt-mpi

# prefix relative to the .pc file, so a staged (DESTDIR) or moved prefix works as installed
PC_HEAD = 'prefix=$${pcfiledir}/../..\nlibdir=$${prefix}/lib\nincludedir=$${prefix}/include\n\n'

vibopt.pc: Makefile
	@printf $(PC_HEAD)'Name: vibopt\nDescription: engine-mount layout design (analysis and optimisation)\nVersion: %s\nRequires.private: %s\nLibs: -L$${libdir} -lvibopt\nLibs.private: %s -lpthread %s -lm\nCflags: -I$${includedir}\n' \
	  '$(VERSION)' '$(CORE_PKGS)' '$(SUNDIALS_LIBS)' '$(MVEC)' > $@

vibopt-report.pc: Makefile
	@printf $(PC_HEAD)'Name: vibopt-report\nDescription: engine-mount layout design: reports, plots and trade studies\nVersion: %s\nRequires: vibopt\nRequires.private: plplot\nLibs: -L$${libdir} -lvibopt-report\nCflags: -I$${includedir}\n' \
	  '$(VERSION)' > $@

# --- the Python module ---------------------------------------------------------
# make python: build/python/vibopt/ (the package and its extension _vibopt, linked against
# the build's shared libraries with a run path found from the build tree), for
# PYTHONPATH=build/python. The interpreter: Debian's python3 with numpy where it is there.
PYTHON   ?= $(if $(wildcard /usr/bin/python3),/usr/bin/python3,python3)
PY_SRC   := $(wildcard src/python/*.c)
PY_HDRS  := $(wildcard src/python/*.h)
PY_PKG   := $(wildcard src/python/vibopt/*.py)
PY_OUT   := $(B)/python/vibopt
PY_EXT   = $(shell $(PYTHON) -c 'import sysconfig; print(sysconfig.get_config_var("EXT_SUFFIX"))')
PY_CFLAGS = $(shell $(PYTHON)-config --includes 2>/dev/null || \
              $(PYTHON) -c 'import sysconfig; print("-I" + sysconfig.get_paths()["include"])') \
            -I$(shell $(PYTHON) -c 'import numpy; print(numpy.get_include())')
# where make install puts the package: the interpreter's platlib under PREFIX (Debian's
# /usr/local/lib/python3.X/dist-packages for PREFIX=/usr/local)
PY_SITE   = $(shell $(PYTHON) src/python/sitedir.py $(PREFIX))
# the project's warnings but -Wpedantic: numpy's C API macros cast object pointers to functions
PY_WARN  := -std=c11 -Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes -Wconversion
PY_OBJ    = $(PY_SRC:src/python/%.c=$(B)/python/obj/%.o)

$(B)/python/obj/%.o: src/python/%.c $(PY_HDRS) $(HDRS)
	@mkdir -p $(dir $@)
	$(CC) -D_GNU_SOURCE -Iinclude $(PY_CFLAGS) $(PY_WARN) $(OPT) -fPIC -fvisibility=hidden \
	  $(CFLAGS) -c $< -o $@

# the run path: the build tree ($ORIGIN/../../..) when built, $(PREFIX)/lib when installed;
# the SONAME links too (the extension loads libvibopt.so.0: without them import fails)
$(B)/python/_vibopt.so: $(PY_SRC:src/python/%.c=$(B)/python/obj/%.o) libvibopt.so libvibopt-report.so \
                        libvibopt.so.$(SOMAJOR) libvibopt-report.so.$(SOMAJOR)
	$(CC) -shared $(OPT) $(LDFLAGS) -o $@ $(filter %.o,$^) -L. -lvibopt-report -lvibopt \
	  -Wl,-rpath,'$$ORIGIN/../../..'

.PHONY: python
python: $(B)/python/_vibopt.so $(PY_PKG)
	@mkdir -p $(PY_OUT)
	cp $(PY_PKG) $(PY_OUT)/
	cp $(B)/python/_vibopt.so $(PY_OUT)/_vibopt$(PY_EXT)

# tests/cli/python.sh runs tests/python with pytest against build/python

# --- tests -------------------------------------------------------------------
$(B)/tests/%: tests/%.c $(STATIC_LIBS) $(HDRS)
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS_ALL) -I$(B)/tests $(WARN) -O1 -g $(CFLAGS) $< -o $@ $(STATIC_LIBS) $(TLIBS) $(LIBS)

# libvibopt(3)'s example sweep.c, as tests/test_api.c and tests/cli/install.sh compile it
$(B)/tests/sweep_example.c: src/cli/libvibopt.3 tests/tools/man_example.sh
	@mkdir -p $(dir $@)
	sh tests/tools/man_example.sh $< sweep.c > $@.tmp && test -s $@.tmp && mv $@.tmp $@

$(B)/tests/test_api $(B)/asan-tests/test_api: $(B)/tests/sweep_example.c

# the README's library example, as tests/test_api.c and tests/cli/install.sh compile it: the
# first C block of its "The library in ten lines of C" section
README_EXAMPLE = awk '/^\#\# The library in ten lines/ {s = 1} s && /^```c$$/ {c = 1; next} c && /^```$$/ {exit} c {print}' README.md

$(B)/tests/readme_example.c: README.md
	@mkdir -p $(dir $@)
	$(README_EXAMPLE) > $@.tmp && test -s $@.tmp && mv $@.tmp $@

$(B)/tests/test_api $(B)/asan-tests/test_api: $(B)/tests/readme_example.c

# test_args calls every function the shared libraries export, with NULL arguments: the
# calls are generated from their export list and the public prototypes
$(B)/tests/null_calls.inc: tests/tools/null_calls.py $(SO_CORE) $(SO_REP) $(HDRS)
	@mkdir -p $(dir $@)
	nm -D --defined-only $(SO_CORE) $(SO_REP) | python3 tests/tools/null_calls.py include > $@.tmp
	mv $@.tmp $@

$(B)/tests/test_args $(B)/asan-tests/test_args: $(B)/tests/null_calls.inc libvibopt.so libvibopt-report.so

$(B)/asan-tests/%: tests/%.c $(B)/libvibopt-asan.a $(HDRS)
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS_ALL) -I$(B)/tests $(WARN) -O1 -g $(SAN) $(CFLAGS) $< -o $@ $(B)/libvibopt-asan.a $(TLIBS) $(LIBS)

tests: $(TESTS) $(ATESTS) vibopt libs man python $(B)/bench   # the bench built too, so it cannot rot

# --- the other builds make check runs the harmonic tests in ---------------------------------
# clang (warnings are errors here: the library, the command and the tests stay clean with
# both compilers), and GCC with -DVO_NO_PAIRS (the scalar code alone) and -DVO_NO_QUAD (no
# AVX2 lanes): every variant the harmonic module can be built as. The variant builds compile
# only the harmonic module's translation units, linked ahead of libvibopt.a.
HARMONIC_TESTS := test_harmonic test_harmonic_point test_harmonic_modal test_small_lu
HARMONIC_SRC := $(filter-out %_source.c,$(wildcard src/solve/harmonic*.c)) src/solve/small_lu.c
VARIANTS     := nopairs noquad
VFLAGS_nopairs := -DVO_NO_PAIRS
VFLAGS_noquad  := -DVO_NO_QUAD
CLANG_WARN   := $(WARN) -Werror
CL           := $(B)/clang
VTESTS   := $(foreach v,clang $(VARIANTS),$(HARMONIC_TESTS:%=$(B)/$(v)/tests/%))

$(CL)/obj/%.o: src/%.c
	@mkdir -p $(dir $@)
	$(CLANG) $(CPPFLAGS_ALL) $(DEPFLAGS) $(CLANG_WARN) $(OPT) $(MATH) $(VIS) $(CFLAGS) -c $< -o $@

$(CL)/libvibopt.a: $(CORE_SRC:src/%.c=$(CL)/obj/%.o)
	rm -f $@ && ar rcs $@ $^

$(CL)/libvibopt-report.a: $(REP_SRC:src/%.c=$(CL)/obj/%.o)
	rm -f $@ && ar rcs $@ $^

CL_LIBS := $(CL)/libvibopt-report.a $(CL)/libvibopt.a

$(CL)/vibopt: $(CLI_SRC:src/%.c=$(CL)/obj/%.o) $(CL_LIBS)
	$(CLANG) $(OPT) $(LDFLAGS) -o $@ $(filter %.o,$^) $(CL_LIBS) $(LIBS)

$(CL)/tests/%: tests/%.c $(CL_LIBS) $(HDRS)
	@mkdir -p $(dir $@)
	$(CLANG) $(CPPFLAGS_ALL) -I$(B)/tests $(CLANG_WARN) -O1 -g $(CFLAGS) $< -o $@ $(CL_LIBS) $(TLIBS) $(LIBS)

define VARIANT_RULES
$(B)/$(1)/obj/%.o: src/%.c
	@mkdir -p $$(dir $$@)
	$$(CC) $$(CPPFLAGS_ALL) $$(VFLAGS_$(1)) $$(DEPFLAGS) $$(WARN) $$(OPT) $$(MATH) $$(VIS) $$(CFLAGS) -c $$< -o $$@

$(B)/$(1)/tests/%: tests/%.c $$(HARMONIC_SRC:src/%.c=$(B)/$(1)/obj/%.o) $$(STATIC_LIBS) $$(HDRS)
	@mkdir -p $$(dir $$@)
	$$(CC) $$(CPPFLAGS_ALL) $$(VFLAGS_$(1)) -I$(B)/tests $$(WARN) -O1 -g $$(CFLAGS) $$< -o $$@ \
	  $$(HARMONIC_SRC:src/%.c=$(B)/$(1)/obj/%.o) $$(STATIC_LIBS) $$(TLIBS) $$(LIBS)
endef
$(foreach v,$(VARIANTS),$(eval $(call VARIANT_RULES,$(v))))

-include $(wildcard $(CL)/obj/*/*.d $(foreach v,$(VARIANTS),$(B)/$(v)/obj/*/*.d))

variants: $(VTESTS) $(CL)/vibopt

# the runs in two lanes side by side (tests/tools/lanes.sh), one per core
_check: tests variants
	@export ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 OPENBLAS_NUM_THREADS=1; \
	sh tests/tools/lanes.sh $(B)/check $(TESTS) $(ATESTS) $(VTESTS)
	@echo "make check: all tests passed"

JOBS ?= $(shell nproc 2>/dev/null || echo 2)

check: deps
	@$(MAKE) --no-print-directory -j$(JOBS) tests variants
	@$(MAKE) --no-print-directory _check

_demo: vibopt
	./vibopt problems/engine.problem --out results/engine

demo: deps
	@$(MAKE) --no-print-directory -j$(JOBS) vibopt
	@$(MAKE) --no-print-directory _demo

# --- benchmark ---------------------------------------------------------------
$(B)/bench: $(BENCH_SRC) $(STATIC_LIBS) $(HDRS)
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS_ALL) $(WARN) -O2 -g $(CFLAGS) $(BENCH_SRC) -o $@ $(STATIC_LIBS) $(LIBS)

_bench: $(B)/bench vibopt python $(B)/python/bench_loop
	OPENBLAS_NUM_THREADS=1 ./$(B)/bench problems/engine.problem
	sh tests/bench/jobs.sh ./vibopt
	sh tests/bench/python.sh

# the C side of the Python row (tests/bench/python.sh)
$(B)/python/bench_loop: tests/python/bench_loop.c libvibopt.so $(HDRS)
	@mkdir -p $(dir $@)
	$(CC) -std=c11 $(WARN) -O2 -Iinclude $(CFLAGS) $< -o $@ -L. -lvibopt -Wl,-rpath,'$$ORIGIN/../..'

bench: deps
	@$(MAKE) --no-print-directory OPT=-O2 _bench

# --- install -------------------------------------------------------------------
LIBDIR_I := $(DESTDIR)$(PREFIX)/lib
MANDIR_I := $(DESTDIR)$(PREFIX)/share/man
DATADIR_I := $(DESTDIR)$(PREFIX)/share/vibopt

# (the installed extension is linked here, its run path being PREFIX/lib)
install: vibopt libs man python
	install -d $(DESTDIR)$(PREFIX)/bin $(LIBDIR_I)/pkgconfig $(DESTDIR)$(PREFIX)/include/vibopt \
	  $(MANDIR_I)/man1 $(MANDIR_I)/man3 $(MANDIR_I)/man5 $(MANDIR_I)/man7 $(DATADIR_I)
	install -m 755 vibopt $(DESTDIR)$(PREFIX)/bin/vibopt
	install -m 644 $(STATIC_LIBS) $(LIBDIR_I)/
	install -m 755 $(SO_CORE) $(SO_REP) $(LIBDIR_I)/
	ln -sf $(SO_CORE) $(LIBDIR_I)/libvibopt.so.$(SOMAJOR)
	ln -sf libvibopt.so.$(SOMAJOR) $(LIBDIR_I)/libvibopt.so
	ln -sf $(SO_REP) $(LIBDIR_I)/libvibopt-report.so.$(SOMAJOR)
	ln -sf libvibopt-report.so.$(SOMAJOR) $(LIBDIR_I)/libvibopt-report.so
	install -m 644 vibopt.pc vibopt-report.pc $(LIBDIR_I)/pkgconfig/
	install -m 644 include/vibopt.h $(DESTDIR)$(PREFIX)/include/vibopt.h
	install -m 644 include/vibopt/*.h $(DESTDIR)$(PREFIX)/include/vibopt/
	install -m 644 $(MAN1) $(MANDIR_I)/man1/
	install -m 644 $(MAN3) $(MANDIR_I)/man3/
	install -m 644 $(MAN5) $(MANDIR_I)/man5/
	install -m 644 $(MAN7) $(MANDIR_I)/man7/
	install -m 644 $(SCHEMA) $(DATADIR_I)/
	$(CC) -shared $(OPT) $(LDFLAGS) -o $(B)/python/_vibopt-install.so $(PY_OBJ) -L. \
	  -lvibopt-report -lvibopt -Wl,-rpath,$(PREFIX)/lib
	install -d $(DESTDIR)$(PY_SITE)/vibopt
	install -m 644 $(PY_PKG) $(DESTDIR)$(PY_SITE)/vibopt/
	install -m 755 $(B)/python/_vibopt-install.so $(DESTDIR)$(PY_SITE)/vibopt/_vibopt$(PY_EXT)

uninstall:
	rm -f $(DESTDIR)$(PREFIX)/bin/vibopt $(DESTDIR)$(PREFIX)/include/vibopt.h \
	      $(addprefix $(LIBDIR_I)/,$(STATIC_LIBS) $(SHARED_LIBS)) \
	      $(LIBDIR_I)/pkgconfig/vibopt.pc $(LIBDIR_I)/pkgconfig/vibopt-report.pc \
	      $(foreach m,$(MANPAGES),$(MANDIR_I)/man$(subst .,,$(suffix $(m)))/$(notdir $(m))) \
	      $(DATADIR_I)/$(notdir $(SCHEMA))
	rm -rf $(DESTDIR)$(PREFIX)/include/vibopt $(DESTDIR)$(PY_SITE)/vibopt
	rmdir $(DATADIR_I) 2>/dev/null || :

clean:
	rm -rf $(B) $(STATIC_LIBS) $(SHARED_LIBS) vibopt vibopt-mpi vibopt-mpi.tmp vibopt.pc vibopt-report.pc

# --- fuzzing (clang libFuzzer) -------------------------------------------------
# make fuzz FUZZ_SECONDS=N [FUZZ_TARGET=problem|table]
FUZZ_SECONDS ?= 60
FUZZ_TARGET  ?= problem
# (-Wno-pass-failed: at -O1 clang does not always unroll where the harmonic code asks it to)
FUZZ_FLAGS   := -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
                -Wno-pass-failed
FUZZ_CORPUS  := $(B)/fuzz/corpus-$(FUZZ_TARGET)

$(B)/fuzz/fuzz_%: tests/fuzz/fuzz_%.c $(LIB_SRC) $(HDRS)
	@mkdir -p $(dir $@)
	$(CLANG) $(CPPFLAGS_ALL) -Itests $(FUZZ_FLAGS) $< $(LIB_SRC) -o $@ $(LIBS)

# seeds: the problem files for the problem target, the CSV tables for the table target
_fuzz: $(B)/fuzz/fuzz_$(FUZZ_TARGET)
	@mkdir -p $(FUZZ_CORPUS) $(B)/fuzz/artifacts
	@if [ "$(FUZZ_TARGET)" = table ]; then cp tests/bad/*.csv tests/problems/*.csv $(FUZZ_CORPUS)/; \
	 else cp problems/*.problem tests/bad/*.problem tests/problems/*.problem $(FUZZ_CORPUS)/; fi 2>/dev/null || true
	cd tests && ../$(B)/fuzz/fuzz_$(FUZZ_TARGET) -max_total_time=$(FUZZ_SECONDS) -timeout=10 \
	  -artifact_prefix=../$(B)/fuzz/artifacts/ -print_final_stats=1 \
	  -rss_limit_mb=2048 -max_len=65536 -dict=fuzz/$(FUZZ_TARGET).dict \
	  ../$(FUZZ_CORPUS) fuzz/regressions$(if $(filter table,$(FUZZ_TARGET)),-table)

fuzz: deps
	@command -v $(CLANG) >/dev/null || { echo "fuzz: needs clang and libclang-rt-14-dev"; exit 1; }
	@$(MAKE) --no-print-directory _fuzz
