# railquake — build, test, benchmark, install.
# Plain make: CC, CFLAGS, PREFIX, DESTDIR and BUILD are overridable.
CC      = cc
CFLAGS  = -O2 -g
PREFIX  = /usr/local
DESTDIR =
BUILD   = build

# -ffp-contract=off: no fused multiply-add, so numbers are reproducible across builds.
RQ_CFLAGS   = -std=c11 -Wall -Wextra -Werror -ffp-contract=off \
              -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE
RQ_CPPFLAGS = -Isrc -I/usr/include/suitesparse
RQ_LDLIBS   = -lsundials_cvode -lsundials_kinsol -lsundials_nvecserial -lsundials_sunlinsolklu \
              -lsundials_sunmatrixsparse -lklu -lfftw3 -lm
# Only the test drivers use LAPACK (LAPACKE dgeev: the eigenvalues of the models'
# Jacobians); the program does not link it.
TEST_LDLIBS = -llapacke -llapack

LIB_SRC  = $(filter-out src/main.c,$(wildcard src/*.c))
LIB_OBJ  = $(LIB_SRC:src/%.c=$(BUILD)/obj/%.o)
TEST_SRC = $(wildcard tests/*.c)
TEST_BIN = $(TEST_SRC:tests/%.c=$(BUILD)/tests/%)
BENCH_SRC = $(wildcard tools/bench_*.c)
BENCH_BIN = $(BENCH_SRC:tools/%.c=$(BUILD)/tools/%)

all: $(BUILD)/railquake

$(BUILD)/obj/%.o: src/%.c $(wildcard src/*.h)
	@mkdir -p $(@D)
	$(CC) $(RQ_CFLAGS) $(CFLAGS) $(RQ_CPPFLAGS) $(CPPFLAGS) -c -o $@ $<

$(BUILD)/librailquake.a: $(LIB_OBJ)
	@rm -f $@
	ar rcs $@ $^

$(BUILD)/railquake: $(BUILD)/obj/main.o $(BUILD)/librailquake.a
	$(CC) $(CFLAGS) $(LDFLAGS) -o $@ $^ $(RQ_LDLIBS) $(LDLIBS)

$(BUILD)/tests/%: tests/%.c $(wildcard tests/*.h) $(BUILD)/librailquake.a
	@mkdir -p $(@D)
	$(CC) $(RQ_CFLAGS) $(CFLAGS) $(RQ_CPPFLAGS) $(CPPFLAGS) -Itests $(LDFLAGS) -o $@ $< \
		$(BUILD)/librailquake.a $(RQ_LDLIBS) $(TEST_LDLIBS) $(LDLIBS)

$(BUILD)/tools/%: tools/%.c $(wildcard tools/*.h) $(BUILD)/librailquake.a
	@mkdir -p $(@D)
	$(CC) $(RQ_CFLAGS) $(CFLAGS) $(RQ_CPPFLAGS) $(CPPFLAGS) $(LDFLAGS) -o $@ $< \
		$(BUILD)/librailquake.a $(RQ_LDLIBS) $(LDLIBS)

# Test helper: frames and drawn pixels in a PNG screenshot (libpng), for reduce_browser.t.
$(BUILD)/tools/pngregions: tools/pngregions.c
	@mkdir -p $(@D)
	$(CC) $(RQ_CFLAGS) $(CFLAGS) $(CPPFLAGS) $(LDFLAGS) -o $@ $< -lpng $(LDLIBS)

tests: $(BUILD)/railquake $(TEST_BIN) $(BUILD)/tools/pngregions

# The whole suite: C unit drivers and TAP shell tests (tests/*.t).
check: tests
	sh tests/run.sh $(BUILD)

# AddressSanitizer + UBSan build running the whole suite.
asan:
	$(MAKE) BUILD=build-asan \
	  CFLAGS="-O1 -g -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer" \
	  LDFLAGS="-fsanitize=address,undefined" check

# libFuzzer harnesses (tests/fuzz/fuzz_*.c: the record readers, the kvfile / campaign
# parser, the result-CSV reader), built with Debian's clang (packages clang and
# libclang-rt-14-dev) under ASan + UBSan into $(FUZZ_BUILD); each runs FUZZ_SECONDS from
# its seed corpus tests/fuzz/corpus/NAME (new inputs go to $(FUZZ_BUILD)/corpus/NAME,
# never into tests/); a crash, leak, timeout or UB report fails the target and leaves
# the input as $(FUZZ_BUILD)/NAME-crash-*.
FUZZ_CC      = clang
FUZZ_SECONDS = 60
FUZZ_BUILD   = build-fuzz
FUZZ_SAN     = -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
FUZZ_SRC     = $(wildcard tests/fuzz/fuzz_*.c)
FUZZ_BIN     = $(FUZZ_SRC:tests/fuzz/%.c=$(FUZZ_BUILD)/%)

fuzz: fuzz-build
	sh tools/fuzz.sh $(FUZZ_BUILD) $(FUZZ_SECONDS)

fuzz-build:
	$(MAKE) BUILD=$(FUZZ_BUILD) CC=$(FUZZ_CC) \
	  CFLAGS="-O1 -g -fsanitize=fuzzer-no-link $(FUZZ_SAN)" $(FUZZ_BUILD)/librailquake.a
	$(MAKE) $(FUZZ_BIN)

$(FUZZ_BUILD)/fuzz_%: tests/fuzz/fuzz_%.c $(FUZZ_BUILD)/librailquake.a $(wildcard src/*.h)
	$(FUZZ_CC) $(RQ_CFLAGS) -O1 -g -fsanitize=fuzzer $(FUZZ_SAN) $(RQ_CPPFLAGS) -o $@ $< \
		$(FUZZ_BUILD)/librailquake.a $(RQ_LDLIBS)

bench: $(BUILD)/railquake $(BENCH_BIN)
	sh tools/bench.sh $(BUILD)

# Dependencies from Debian, installed only when missing: what the program and its main
# job need (tools/deps.sh --list prints them); 'make test' adds the test suite's.
deps:
	sh tools/deps.sh

# The README's two commands.
test:
	sh tools/deps.sh --tests
	$(MAKE) check

demo: deps
	$(MAKE) all
	sh tools/demo.sh $(BUILD)

# The paper's campaign end to end (jobs/paper.campaign: the six paper records from
# ../shared/records, State C, PGA 0.01 ... 0.10 g, then the adaptive ladder until each
# record reaches Q/P 0.20): plan, run, reduce into results/paper/.
# The reduction is made even when some jobs failed (the report says which levels are
# missing); the target then fails with the run's status.
paper: deps
	$(MAKE) all
	$(BUILD)/railquake plan jobs/paper.campaign
	$(BUILD)/railquake run paper; status=$$?; $(BUILD)/railquake reduce paper && exit $$status

# The fragility campaign (jobs/fragility.campaign: 21 motions, the paper's six records, the
# three alternates and six stochastic motions of each of two site classes, both parameter
# sets, 0.02 ... 0.10 g and the ladder up to Q/P 0.20) into results/fragility/.
fragility: deps
	$(MAKE) all
	$(BUILD)/railquake plan jobs/fragility.campaign
	$(BUILD)/railquake run fragility; status=$$?; $(BUILD)/railquake reduce fragility && exit $$status

# The paper's Table 6 on the 3D model for each track model (jobs/table6.campaign: El Centro
# 0.1 g, C at rest, A and B at 100-300 km/h on the rigid, lumped and FE tracks; 21 jobs,
# the FE ones minutes each) into results/table6/.
table6: deps
	$(MAKE) all
	$(BUILD)/railquake plan jobs/table6.campaign
	$(BUILD)/railquake run table6; status=$$?; $(BUILD)/railquake reduce table6 && exit $$status

# The paper's 3D campaign on the design's grid (jobs/paper3d.campaign: six records x ten
# PGA levels, A at 100-300 km/h, B at 100-400 km/h, C at rest, three seeds; 618 jobs) into
# results/paper3d/, on the FE track: run whole under solver-17 (version 0.5), its jobs
# took 32,155 s of CPU (State A 49-62 s a job, B 48-80 s, C 2.4 s), 4.5 h on two idle
# cores; a job held longer than PAPER3D_TIMEOUT fails instead of holding the campaign.
PAPER3D_TIMEOUT = 1200
paper3d: deps
	$(MAKE) all
	$(BUILD)/railquake plan jobs/paper3d.campaign
	$(BUILD)/railquake run paper3d --timeout $(PAPER3D_TIMEOUT); status=$$?; $(BUILD)/railquake reduce paper3d && exit $$status

# Running-safety limit curves (jobs/limitcurve.campaign: the five-cycle sine at 15
# frequencies over 0.3-3 Hz, both 2D parameter sets, the ladder up to a 25 mm lift, then
# --refine of every crossing of Q/P 0.2, 0.8, dP/P 0.6 and lift 25 mm to 4 %) into
# results/limitcurve/{limitcurve.csv,fig_limitcurve.svg,report.html}. Runs beyond the
# model's range fail and leave their levels out (--keep-going); the target then fails. A job
# held in the flange's root-to-flank passage (models/README.md, known limit) fails after 60 s.
LIMITCURVE_LIMITS = --qp-limits 0.2,0.8 --unloading-limits 0.6 --lift-limits 25
limitcurve: deps
	$(MAKE) all
	$(BUILD)/railquake plan jobs/limitcurve.campaign
	$(BUILD)/railquake run limitcurve --timeout 60; status=$$?; \
	$(BUILD)/railquake reduce limitcurve $(LIMITCURVE_LIMITS) --refine --refine-tol 4% \
	  --refine-bases max_qp,max_unloading,max_lift_mm --keep-going --timeout 60 && exit $$status

# The limit curves of the 3D model at 0 and 300 km/h (jobs/limitcurve3d-0.campaign,
# jobs/limitcurve3d-300.campaign: 8 frequencies over 0.3-3 Hz, crh-3d, State C) into
# results/limitcurve3d-0/ and results/limitcurve3d-300/.
limitcurve3d: deps
	$(MAKE) all
	status=0; for v in 0 300; do \
	  $(BUILD)/railquake plan jobs/limitcurve3d-$$v.campaign && \
	  { $(BUILD)/railquake run limitcurve3d-$$v --timeout 60 || status=1; } && \
	  $(BUILD)/railquake reduce limitcurve3d-$$v $(LIMITCURVE_LIMITS) --refine --refine-tol 8% \
	    --refine-bases max_qp,max_unloading,max_lift_mm --keep-going --timeout 60 || exit 1; \
	done; exit $$status

# What the threshold depends on (jobs/sensitivity.campaign: the six paper records, both 2D
# parameter sets, 13 chosen values each set low and high one at a time, the ladder up to
# Q/P 0.20) into results/sensitivity/{sensitivity.csv,fig_tornado.svg,report.html}.
sensitivity: deps
	$(MAKE) all
	$(BUILD)/railquake plan jobs/sensitivity.campaign
	$(BUILD)/railquake run sensitivity; status=$$?; \
	$(BUILD)/railquake reduce sensitivity && exit $$status

# Vertical shaking: the threshold with and without the vertical component, in 2D
# (jobs/vertical.campaign: El Centro RSN6 180 alone and with its UP component, both 2D
# sets; jobs/vertical-ratio.campaign: the six paper records with a vertical of 2/3 of the
# horizontal) and in 3D (jobs/vertical3d-0.campaign, jobs/vertical3d-300.campaign: El
# Centro RSN6 180 alone and with UP, crh-3d, State C at 0 and 300 km/h;
# jobs/vertical3d-ratio.campaign: the six paper records with 2/3 of the horizontal, at
# rest) into results/NAME/ for each of VERTICAL_CAMPAIGNS.
VERTICAL_CAMPAIGNS = vertical vertical-ratio vertical3d-0 vertical3d-300 vertical3d-ratio
vertical: deps
	$(MAKE) all
	for c in $(VERTICAL_CAMPAIGNS); do $(BUILD)/railquake plan jobs/$$c.campaign || exit 1; done
	status=0; for c in $(VERTICAL_CAMPAIGNS); do $(BUILD)/railquake run $$c || status=1; done; \
	for c in $(VERTICAL_CAMPAIGNS); do $(BUILD)/railquake reduce $$c || exit 1; done; exit $$status

# The paper's 50 gal explained (jobs/paper-gap.campaign: El Centro and Tianjin, both 2D
# sets, cumulative steps toward a lower threshold) into results/paper-gap/{steps.csv,report.html}.
paper-gap: deps
	$(MAKE) all
	$(BUILD)/railquake plan jobs/paper-gap.campaign
	$(BUILD)/railquake run paper-gap; status=$$?; $(BUILD)/railquake reduce paper-gap && exit $$status

# The campaigns the project ships (make install's; a user's own jobs/*.campaign stays)
SHIPPED_CAMPAIGNS = demo fragility limitcurve limitcurve3d-0 limitcurve3d-300 paper-gap paper \
  paper3d sensitivity table6 vertical-ratio vertical vertical3d-0 vertical3d-300 vertical3d-ratio

install: $(BUILD)/railquake
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/share/railquake \
	  $(DESTDIR)$(PREFIX)/share/man/man1
	install -m 0755 $(BUILD)/railquake $(DESTDIR)$(PREFIX)/bin/railquake
	install -m 0644 man/railquake.1 $(DESTDIR)$(PREFIX)/share/man/man1/railquake.1
	# the shipped kinds of file alone, as regular files (cp -R took editor backups, a
	# user's scratch files and a symlinked directory as a link into the tree)
	install -d $(DESTDIR)$(PREFIX)/share/railquake/records $(DESTDIR)$(PREFIX)/share/railquake/models/profiles
	install -m 0644 records/*.rec records/*.site $(DESTDIR)$(PREFIX)/share/railquake/records/
	install -m 0644 models/*.params models/README.md $(DESTDIR)$(PREFIX)/share/railquake/models/
	install -m 0644 models/profiles/*.prof models/profiles/README.md \
	  $(DESTDIR)$(PREFIX)/share/railquake/models/profiles/
	# the shipped campaigns alone: jobs/NAME/ holds a local campaign's queue and journal
	install -d $(DESTDIR)$(PREFIX)/share/railquake/jobs
	install -m 0644 $(SHIPPED_CAMPAIGNS:%=jobs/%.campaign) $(DESTDIR)$(PREFIX)/share/railquake/jobs/

clean:
	rm -rf build build-asan build-fuzz

.PHONY: all tests check asan fuzz fuzz-build bench deps test demo paper paper3d table6 fragility limitcurve \
        sensitivity vertical paper-gap limitcurve3d install clean
.DELETE_ON_ERROR:
