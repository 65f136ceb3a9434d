# scanlit — see README.md. `make demo` renders scenes/ into out/, `make check`
# runs the tests; both install missing build dependencies first (make deps).

PREFIX  ?= /usr/local
DESTDIR ?=
BINDIR   = $(PREFIX)/bin
LIBDIR   = $(PREFIX)/lib
INCDIR   = $(PREFIX)/include
MANDIR   = $(PREFIX)/share/man

ifeq ($(SANITIZE),1)
BUILD   ?= build-san
SANFLAGS = -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all
else
BUILD   ?= build
SANFLAGS =
endif

PKGS     = libpng libcjson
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
LIBS     = $(PKG_LIBS) -lpthread -lm

# $(call compile,PREPROCESSOR FLAGS): $< into $@, with its .d file.
compile = $(CC) $(1) $(CPPFLAGS) $(SL_CFLAGS) $(CFLAGS) $(DEPFLAGS) -c $< -o $@
# $(call link,OBJECTS AND LIBRARIES): into $@.
link    = $(CC) $(SL_CFLAGS) $(CFLAGS) $(LDFLAGS) $(1) $(LDLIBS) -o $@

LIB_SRC  = $(wildcard src/*.c)
CLI_SRC  = $(wildcard src/cli/*.c)
CLI_OBJ  = $(CLI_SRC:src/%.c=$(BUILD)/obj/%.o)
LIB_OBJ  = $(LIB_SRC:src/%.c=$(BUILD)/obj/%.o)
LIB      = $(BUILD)/libscanlit.a
BIN      = $(BUILD)/scanlit
TEST_SRC = $(wildcard tests/check_*.c)
TEST_OBJ = $(TEST_SRC:tests/%.c=$(BUILD)/obj/tests/%.o)
TEST_BIN = $(TEST_SRC:tests/%.c=$(BUILD)/tests/%)
TEST_SUPPORT_OBJ = $(patsubst tests/%.c,$(BUILD)/obj/tests/%.o,$(wildcard tests/support/*.c))
BENCH_OBJ = $(BUILD)/obj/bench/bench_load.o
SCENES   = $(wildcard scenes/*.json)

.PHONY: all demo check tests deps install uninstall clean bench golden memcheck textures

all: $(BIN) $(LIB)

$(BUILD)/obj/%.o: src/%.c
	@mkdir -p $(dir $@)
	$(call compile,$(LIB_CPPFLAGS))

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

$(LIB): $(LIB_OBJ)
	@rm -f $@
	ar rcs $@ $^

$(BIN): $(CLI_OBJ) $(LIB)
	$(call link,$^ $(LIBS))

$(TEST_BIN): $(BUILD)/tests/%: $(BUILD)/obj/tests/%.o $(TEST_SUPPORT_OBJ) $(LIB)
	@mkdir -p $(dir $@)
	$(call link,$^ $(CHECK_LIBS) $(LIBS))

tests: $(TEST_BIN) $(BIN)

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
	@BUILD=$(BUILD) sh tests/run.sh $(TEST_BIN)

# Every suite in one process under valgrind: no invalid access, no leak.
memcheck: deps
	@$(MAKE) --no-print-directory tests
	@for t in $(TEST_BIN); do \
	    echo "  memcheck $$t"; \
	    BUILD=$(BUILD) CK_FORK=no valgrind -q --leak-check=full --errors-for-leak-kinds=definite,indirect \
	        --error-exitcode=9 $$t > $(BUILD)/tests/memcheck.log 2>&1 || \
	        { cat $(BUILD)/tests/memcheck.log; exit 1; }; \
	done

$(BUILD)/bench_load: $(BENCH_OBJ) $(LIB)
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
# include and OpenEXR texture of tests/scenes/faults.json (see that file).
# ALLOCFAIL_STEP=K runs every Kth allocation past the first 50 of each.
ALLOCFAIL_BUILD = build-fail
ALLOCFAIL_STEP ?= 1
ifeq ($(MEM_FAULTS),1)
SL_CPPFLAGS += -DSL_MEM_FAULTS
endif
.PHONY: allocfail
$(BUILD)/allocfail: $(BUILD)/obj/tests/allocfail.o $(TEST_SUPPORT_OBJ) $(LIB)
	$(call link,$^ $(CHECK_LIBS) $(LIBS))
-include $(BUILD)/obj/tests/allocfail.d

allocfail: deps
	@$(MAKE) --no-print-directory SANITIZE=1 MEM_FAULTS=1 BUILD=$(ALLOCFAIL_BUILD) \
	    $(ALLOCFAIL_BUILD)/allocfail
	BUILD=$(ALLOCFAIL_BUILD) $(ALLOCFAIL_BUILD)/allocfail -k $(ALLOCFAIL_STEP) $(SCENES)
	BUILD=$(ALLOCFAIL_BUILD) $(ALLOCFAIL_BUILD)/allocfail -k $(ALLOCFAIL_STEP) -e film tests/scenes/faults.json

install: all
	install -d $(DESTDIR)$(BINDIR) $(DESTDIR)$(LIBDIR) $(DESTDIR)$(INCDIR) \
	    $(DESTDIR)$(MANDIR)/man1 $(DESTDIR)$(MANDIR)/man5
	install -m 755 $(BIN) $(DESTDIR)$(BINDIR)/scanlit
	install -m 644 $(LIB) $(DESTDIR)$(LIBDIR)/libscanlit.a
	install -m 644 include/scanlit.h $(DESTDIR)$(INCDIR)/scanlit.h
	install -m 644 man/scanlit.1 $(DESTDIR)$(MANDIR)/man1/scanlit.1
	install -m 644 man/scanlit-scene.5 $(DESTDIR)$(MANDIR)/man5/scanlit-scene.5

uninstall:
	rm -f $(DESTDIR)$(BINDIR)/scanlit $(DESTDIR)$(LIBDIR)/libscanlit.a \
	    $(DESTDIR)$(INCDIR)/scanlit.h $(DESTDIR)$(MANDIR)/man1/scanlit.1 \
	    $(DESTDIR)$(MANDIR)/man5/scanlit-scene.5

clean:
	rm -rf build build-san $(ALLOCFAIL_BUILD) out

-include $(patsubst %.o,%.d,$(LIB_OBJ) $(CLI_OBJ) $(TEST_OBJ) $(TEST_SUPPORT_OBJ) $(BENCH_OBJ))
