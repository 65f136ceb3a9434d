# scanlit — see README.md. `make demo` renders scenes/ into out/, `make check`
# runs the tests; both install missing build dependencies first (make deps).

PREFIX  ?= /usr/local
DESTDIR ?=
BINDIR   = $(PREFIX)/bin
LIBDIR   = $(PREFIX)/lib
INCDIR   = $(PREFIX)/include
MANDIR   = $(PREFIX)/share/man
PCDIR    = $(LIBDIR)/pkgconfig
COMPDIR  = $(PREFIX)/share/bash-completion/completions

ifeq ($(SANITIZE),1)
BUILD   ?= build-san
SANFLAGS = -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all
else ifeq ($(TSAN),1)
BUILD   ?= build-tsan
SANFLAGS = -fsanitize=thread
else
BUILD   ?= build
SANFLAGS =
endif

# zlib (which libpng needs anyway): the PNG writer deflates a frame in
# pieces on several threads, which libpng cannot (src/png_io.c).
PKGS     = libpng libcjson zlib
CC      ?= cc
OPT     ?= -O2 -g
WARN     = -std=c99 -Wall -Wextra -Wpedantic -Wshadow -Wstrict-prototypes -Werror
# The project's own flags. CPPFLAGS, CFLAGS, LDFLAGS and LDLIBS are the
# user's: they come after these in every command, so they add to them (a
# later -O or -D wins) without dropping them.
SL_CPPFLAGS = -D_POSIX_C_SOURCE=200809L -Iinclude
SL_CFLAGS   = $(WARN) $(OPT) $(SANFLAGS)
# Each object's .d file lists the headers it includes (read at the end).
DEPFLAGS    = -MMD -MP
# OpenEXRCore, the C library, alone. OpenEXR 3.1 ships no OpenEXRCore.pc
# and its OpenEXR.pc names the C++ libraries too (OpenEXR, Iex, IlmThread,
# Imath): from it only the -L flags and -lOpenEXRCore are kept.
# libOpenEXRCore links the one library it needs, zlib, itself.
EXR_CORE   = $(shell pkg-config --exists OpenEXRCore 2>/dev/null && echo OpenEXRCore)
EXR_CFLAGS = $(shell pkg-config --cflags $(or $(EXR_CORE),OpenEXR) 2>/dev/null)
EXR_LIBS   = $(if $(EXR_CORE),$(shell pkg-config --libs OpenEXRCore),\
                 $(filter -L% -lOpenEXRCore%,$(shell pkg-config --libs OpenEXR 2>/dev/null)))
PKG_CFLAGS = $(shell pkg-config --cflags $(PKGS) 2>/dev/null) $(EXR_CFLAGS)
PKG_LIBS   = $(shell pkg-config --libs $(PKGS) 2>/dev/null) $(EXR_LIBS)
CHECK_CFLAGS = $(shell pkg-config --cflags check 2>/dev/null)
CHECK_LIBS   = $(shell pkg-config --libs check 2>/dev/null)
# The library and what uses its internal headers (tests, bench_load).
LIB_CPPFLAGS = $(SL_CPPFLAGS) -Isrc $(PKG_CFLAGS)
# The library's objects serve the shared library too; only what
# scanlit.h marks SL_API is visible outside it.
LIB_CODEFLAGS = -fPIC -fvisibility=hidden
LIBS     = $(PKG_LIBS) -lpthread -lm

# $(call compile,PREPROCESSOR FLAGS): $< into $@, with its .d file.
compile = $(CC) $(1) $(CPPFLAGS) $(SL_CFLAGS) $(CFLAGS) $(DEPFLAGS) -c $< -o $@
# $(call link,OBJECTS AND LIBRARIES): into $@.
link    = $(CC) $(SL_CFLAGS) $(CFLAGS) $(LDFLAGS) $(1) $(LDLIBS) -o $@

LIB_SRC  = $(wildcard src/*.c)
CLI_SRC  = $(wildcard src/cli/*.c)
CLI_OBJ  = $(CLI_SRC:src/%.c=$(BUILD)/obj/%.o)
LIB_OBJ  = $(LIB_SRC:src/%.c=$(BUILD)/obj/%.o)
# libscanlit.a and libscanlit.so define only sl_ names; the tests and
# bench_load, which call the internals, link every object as it is.
LIB      = $(BUILD)/libscanlit.a
LIB_INT  = $(BUILD)/libscanlit-internal.a
VERSION  = $(shell sed -n 's/^\#define SL_VERSION "\(.*\)"/\1/p' include/scanlit.h)
SONAME   = libscanlit.so.$(firstword $(subst ., ,$(VERSION)))
SO       = $(BUILD)/libscanlit.so.$(VERSION)
BIN      = $(BUILD)/scanlit
TEST_SRC = $(wildcard tests/check_*.c)
TEST_OBJ = $(TEST_SRC:tests/%.c=$(BUILD)/obj/tests/%.o)
TEST_BIN = $(TEST_SRC:tests/%.c=$(BUILD)/tests/%)
TEST_SUPPORT_OBJ = $(patsubst tests/%.c,$(BUILD)/obj/tests/%.o,$(wildcard tests/support/*.c))
BENCH_OBJ = $(BUILD)/obj/bench/bench_load.o
SCENES   = $(wildcard scenes/*.json)

.PHONY: all demo check tests deps install uninstall clean bench golden memcheck textures

all: $(BIN) $(LIB) $(SO)

$(BUILD)/obj/%.o: src/%.c
	@mkdir -p $(dir $@)
	$(call compile,$(LIB_CPPFLAGS) $(LIB_CODEFLAGS))

# The tool sees only the public header.
$(BUILD)/obj/cli/%.o: src/cli/%.c
	@mkdir -p $(dir $@)
	$(call compile,$(SL_CPPFLAGS))

$(BUILD)/obj/tests/%.o: tests/%.c
	@mkdir -p $(dir $@)
	$(call compile,$(LIB_CPPFLAGS) -Itests/support $(CHECK_CFLAGS))

$(BUILD)/obj/bench/%.o: bench/%.c
	@mkdir -p $(dir $@)
	$(call compile,$(LIB_CPPFLAGS))

$(LIB_INT): $(LIB_OBJ)
	@rm -f $@
	ar rcs $@ $^

$(BIN): $(CLI_OBJ) $(LIB)
	$(call link,$^ $(LIBS))

$(TEST_BIN): $(BUILD)/tests/%: $(BUILD)/obj/tests/%.o $(TEST_SUPPORT_OBJ) $(LIB_INT)
	@mkdir -p $(dir $@)
	$(call link,$^ $(CHECK_LIBS) $(LIBS))

tests: $(TEST_BIN) $(BIN) $(SO)

# Installs the build dependencies that pkg-config cannot find.
deps:
	@sh tests/deps.sh

# The sub-make reads pkg-config only after deps has made sure it answers.
demo: deps
	@$(MAKE) --no-print-directory all
	@mkdir -p out
	cd out && ../$(BIN) --progress $(SCENES:%=../%)
	@echo "images in out/"

# Renders scenes/ into tests/golden/: look at every image before committing.
golden: all
	@for s in $(SCENES); do \
	    echo "  golden $$s"; \
	    $(BIN) -q -f 1 -o tests/golden/$$(basename $$s .json).png $$s || exit 1; \
	done

check: deps
	@$(MAKE) --no-print-directory tests
	@BUILD=$(BUILD) SANFLAGS='$(SANFLAGS)' sh tests/run.sh $(TEST_BIN)

# Every suite in one process under valgrind: no invalid access, no leak.
memcheck: deps
	@$(MAKE) --no-print-directory tests
	@for t in $(TEST_BIN); do \
	    echo "  memcheck $$t"; \
	    BUILD=$(BUILD) SANFLAGS='$(SANFLAGS)' CK_FORK=no valgrind -q --leak-check=full --errors-for-leak-kinds=definite,indirect \
	        --error-exitcode=9 $$t > $(BUILD)/tests/memcheck.log 2>&1 || \
	        { cat $(BUILD)/tests/memcheck.log; exit 1; }; \
	done

$(BUILD)/bench_load: $(BENCH_OBJ) $(LIB_INT)
	$(call link,$^ $(LIBS))

# $(call tool,LIBRARIES): the one-file program $< into $@.
tool = $(CC) $(SL_CPPFLAGS) $(CPPFLAGS) $(SL_CFLAGS) $(CFLAGS) $(LDFLAGS) $< $(1) $(LDLIBS) -o $@

$(BUILD)/bench_gen_jobs: bench/gen_jobs.c
	@mkdir -p $(dir $@)
	$(call tool,-lm)

$(BUILD)/bench_peak: bench/peak.c
	@mkdir -p $(dir $@)
	$(call tool,)

$(BUILD)/make_textures: scenes/textures/make_textures.c
	@mkdir -p $(dir $@)
	$(call tool,$(shell pkg-config --cflags --libs libpng 2>/dev/null))

# Writes the example scenes' textures again (they are in git as made).
textures: $(BUILD)/make_textures
	$(BUILD)/make_textures scenes/textures

# Figures on ../shared's workloads and on job scaling; see bench/run.sh
# (BENCH=jobs or BENCH=shared runs one part).
bench: deps
	@$(MAKE) --no-print-directory all $(BUILD)/bench_load $(BUILD)/bench_gen_jobs $(BUILD)/bench_peak
	@BUILD=$(BUILD) sh bench/run.sh

# Allocation failures: the library built with SL_MEM_FAULTS and the
# sanitizers into build-fail/, and tests/allocfail.c failing each of its
# allocations in turn over every scene of scenes/ and the mesh files,
# include and OpenEXR texture of tests/scenes/faults.json (see that file),
# and over a frame made in parts (tests/scenes/parts.json).
# ALLOCFAIL_STEP=K runs every Kth allocation past the first 50 of each.
ALLOCFAIL_BUILD = build-fail
ALLOCFAIL_STEP ?= 1
ifeq ($(MEM_FAULTS),1)
SL_CPPFLAGS += -DSL_MEM_FAULTS
endif
.PHONY: allocfail
$(BUILD)/allocfail: $(BUILD)/obj/tests/allocfail.o $(TEST_SUPPORT_OBJ) $(LIB_INT)
	$(call link,$^ $(CHECK_LIBS) $(LIBS))
-include $(BUILD)/obj/tests/allocfail.d

allocfail: deps
	@$(MAKE) --no-print-directory SANITIZE=1 MEM_FAULTS=1 BUILD=$(ALLOCFAIL_BUILD) \
	    $(ALLOCFAIL_BUILD)/allocfail
	BUILD=$(ALLOCFAIL_BUILD) $(ALLOCFAIL_BUILD)/allocfail -k $(ALLOCFAIL_STEP) $(SCENES)
	BUILD=$(ALLOCFAIL_BUILD) $(ALLOCFAIL_BUILD)/allocfail -k $(ALLOCFAIL_STEP) -e film tests/scenes/faults.json
	BUILD=$(ALLOCFAIL_BUILD) $(ALLOCFAIL_BUILD)/allocfail -k $(ALLOCFAIL_STEP) -p tests/scenes/parts.json

# ---- The library as others link it, and installing ----

# The static library is one relocatable object in which every name that
# is not SL_API has been made local: a program's own mesh_free cannot
# meet the library's. ($(LD) is make's, ld by default.)
OBJCOPY ?= objcopy
$(BUILD)/libscanlit.o: $(LIB_OBJ)
	$(LD) -r -o $@.tmp $^
	$(OBJCOPY) --localize-hidden $@.tmp $@
	@rm -f $@.tmp

$(LIB): $(BUILD)/libscanlit.o
	@rm -f $@
	ar rcs $@ $^

# The shared library exports what src/scanlit.map lets through: sl_ names.
SO_LDFLAGS = -shared -Wl,-soname,$(SONAME) -Wl,--version-script=src/scanlit.map
$(SO): $(LIB_OBJ) src/scanlit.map
	$(call link,$(SO_LDFLAGS) $(LIB_OBJ) $(LIBS))
	ln -sf $(notdir $@) $(BUILD)/$(SONAME)
	ln -sf $(SONAME) $(BUILD)/libscanlit.so

# pkg-config's file, made for PREFIX as it is installed. OpenEXRCore is a
# requirement when it has a .pc of its own, else its flags (EXR_LIBS
# above) go in Libs.private.
PC_SED = -e 's|@PREFIX@|$(PREFIX)|' -e 's|@LIBDIR@|$(LIBDIR)|' -e 's|@INCDIR@|$(INCDIR)|' \
    -e 's|@VERSION@|$(VERSION)|' -e 's|@EXR_REQUIRES@|$(if $(EXR_CORE), $(EXR_CORE))|' \
    -e 's|@EXR_LIBS@|$(strip $(if $(EXR_CORE),,$(EXR_LIBS)))|'

# Every file install writes, as installed (uninstall removes these).
INSTALLED = $(BINDIR)/scanlit $(LIBDIR)/libscanlit.a $(LIBDIR)/libscanlit.so.$(VERSION) \
    $(LIBDIR)/$(SONAME) $(LIBDIR)/libscanlit.so $(INCDIR)/scanlit.h $(PCDIR)/scanlit.pc \
    $(MANDIR)/man1/scanlit.1 $(MANDIR)/man3/scanlit.3 $(MANDIR)/man5/scanlit-scene.5 \
    $(COMPDIR)/scanlit

install: all
	install -d $(DESTDIR)$(BINDIR) $(DESTDIR)$(LIBDIR) $(DESTDIR)$(INCDIR) $(DESTDIR)$(PCDIR) \
	    $(DESTDIR)$(MANDIR)/man1 $(DESTDIR)$(MANDIR)/man3 $(DESTDIR)$(MANDIR)/man5 \
	    $(DESTDIR)$(COMPDIR)
	install -m 755 $(BIN) $(DESTDIR)$(BINDIR)/scanlit
	install -m 644 $(LIB) $(DESTDIR)$(LIBDIR)/libscanlit.a
	install -m 755 $(SO) $(DESTDIR)$(LIBDIR)/libscanlit.so.$(VERSION)
	ln -sf libscanlit.so.$(VERSION) $(DESTDIR)$(LIBDIR)/$(SONAME)
	ln -sf $(SONAME) $(DESTDIR)$(LIBDIR)/libscanlit.so
	install -m 644 include/scanlit.h $(DESTDIR)$(INCDIR)/scanlit.h
	sed $(PC_SED) src/scanlit.pc.in > $(DESTDIR)$(PCDIR)/scanlit.pc
	install -m 644 man/scanlit.1 $(DESTDIR)$(MANDIR)/man1/scanlit.1
	install -m 644 man/scanlit.3 $(DESTDIR)$(MANDIR)/man3/scanlit.3
	install -m 644 man/scanlit-scene.5 $(DESTDIR)$(MANDIR)/man5/scanlit-scene.5
	install -m 644 completion/scanlit $(DESTDIR)$(COMPDIR)/scanlit

uninstall:
	rm -f $(addprefix $(DESTDIR),$(INSTALLED))

clean:
	rm -rf build build-san build-tsan build-fuzz $(ALLOCFAIL_BUILD) out

# ---- fuzzing, ThreadSanitizer, lint ----

# libFuzzer targets of tests/fuzz, built by clang with ASan and UBSan into
# build-fuzz, each run for FUZZ_SECONDS (see tests/fuzz/run.sh).
FUZZ_SECONDS ?= 60
FUZZ_CC       = clang
FUZZ_SAN      = -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all
FUZZ_TARGETS  = scene render obj ply png exr
FUZZ_BIN      = $(FUZZ_TARGETS:%=$(BUILD)/fuzz/fuzz_%)
FUZZ_OBJ      = $(patsubst tests/fuzz/%.c,$(BUILD)/obj/fuzz/%.o,$(wildcard tests/fuzz/*.c))

.PHONY: fuzz fuzz-bin tsan memcheck-demo lint

fuzz: deps
	@$(MAKE) --no-print-directory BUILD=build-fuzz CC=$(FUZZ_CC) \
	    SANFLAGS='$(FUZZ_SAN) -fsanitize=fuzzer-no-link' fuzz-bin
	@FUZZ_SECONDS=$(FUZZ_SECONDS) sh tests/fuzz/run.sh build-fuzz $(FUZZ_TARGETS)

fuzz-bin: $(FUZZ_BIN) $(BUILD)/fuzz/scene.dict

$(BUILD)/obj/fuzz/%.o: tests/fuzz/%.c
	@mkdir -p $(dir $@)
	$(call compile,$(LIB_CPPFLAGS))

$(FUZZ_BIN): $(BUILD)/fuzz/%: $(BUILD)/obj/fuzz/%.o $(BUILD)/obj/fuzz/fuzz_files.o $(LIB_INT)
	@mkdir -p $(dir $@)
	$(call link,$^ $(LIBS)) -fsanitize=fuzzer

# The scene format's keys, from the loader's own lists.
$(BUILD)/fuzz/scene.dict: tests/fuzz/scene_dict.sh $(wildcard src/scene*.c) src/model.c
	@mkdir -p $(dir $@)
	sh tests/fuzz/scene_dict.sh src > $@

# Every Check suite under ThreadSanitizer, in build-tsan; a race report
# fails the suite (or the tool a suite runs) with status 66. Code runs
# several times slower under it: each test case's time limit is 10 times
# its own.
tsan: deps
	@TSAN_OPTIONS="suppressions=$(CURDIR)/tests/tsan.supp $$TSAN_OPTIONS" \
	    CK_TIMEOUT_MULTIPLIER=$${CK_TIMEOUT_MULTIPLIER:-10} \
	    $(MAKE) --no-print-directory TSAN=1 check

# make demo's renders under valgrind, into $(BUILD)/memcheck-demo: no
# invalid access and no leak of any kind, reachable ones included.
memcheck-demo: deps
	@$(MAKE) --no-print-directory all
	@rm -rf $(BUILD)/memcheck-demo && mkdir -p $(BUILD)/memcheck-demo
	cd $(BUILD)/memcheck-demo && valgrind -q --leak-check=full --show-leak-kinds=all \
	    --errors-for-leak-kinds=all --error-exitcode=9 $(CURDIR)/$(BIN) $(SCENES:%=$(CURDIR)/%)

# cppcheck and clang-tidy; see tests/lint.sh for what they may not say.
lint: deps
	@LINT_CFLAGS="$(PKG_CFLAGS) $(CHECK_CFLAGS)" \
	    LINT_CJSON="$$(pkg-config --cflags-only-I libcjson)" sh tests/lint.sh

-include $(patsubst %.o,%.d,$(FUZZ_OBJ))
-include $(patsubst %.o,%.d,$(LIB_OBJ) $(CLI_OBJ) $(TEST_OBJ) $(TEST_SUPPORT_OBJ) $(BENCH_OBJ))
