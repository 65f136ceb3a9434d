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

PKGS     = libpng OpenEXR libcjson
CC      ?= cc
OPT     ?= -O2 -g
WARN     = -std=c99 -Wall -Wextra -Wpedantic -Wshadow -Wstrict-prototypes -Werror
CPPFLAGS = -D_POSIX_C_SOURCE=200809L -Iinclude -Isrc
PKG_CFLAGS = $(shell pkg-config --cflags $(PKGS) 2>/dev/null)
PKG_LIBS   = $(shell pkg-config --libs $(PKGS) 2>/dev/null)
CHECK_CFLAGS = $(shell pkg-config --cflags check 2>/dev/null)
CHECK_LIBS   = $(shell pkg-config --libs check 2>/dev/null)
ALL_CFLAGS = $(WARN) $(OPT) $(SANFLAGS) $(CPPFLAGS) $(PKG_CFLAGS) $(CFLAGS)
LIBS     = $(PKG_LIBS) -lpthread -lm

LIB_SRC  = $(wildcard src/*.c)
CLI_SRC  = $(wildcard src/cli/*.c)
CLI_OBJ  = $(CLI_SRC:src/%.c=$(BUILD)/obj/%.o)
LIB_OBJ  = $(LIB_SRC:src/%.c=$(BUILD)/obj/%.o)
LIB      = $(BUILD)/libscanlit.a
BIN      = $(BUILD)/scanlit
TEST_SRC = $(wildcard tests/check_*.c)
TEST_BIN = $(TEST_SRC:tests/%.c=$(BUILD)/tests/%)
TEST_SUPPORT = $(wildcard tests/support/*.c)
SCENES   = $(wildcard scenes/*.json)

.PHONY: all demo check tests deps install uninstall clean bench golden memcheck

all: $(BIN) $(LIB)

$(BUILD)/obj/%.o: src/%.c $(wildcard src/*.h include/*.h)
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -c $< -o $@

# The tool sees only the public header.
$(BUILD)/obj/cli/%.o: src/cli/%.c src/cli/cli.h include/scanlit.h
	@mkdir -p $(dir $@)
	$(CC) $(WARN) $(OPT) $(SANFLAGS) -D_POSIX_C_SOURCE=200809L -Iinclude $(CFLAGS) -c $< -o $@

$(LIB): $(LIB_OBJ)
	@rm -f $@
	ar rcs $@ $^

$(BIN): $(CLI_OBJ) $(LIB)
	$(CC) $(ALL_CFLAGS) $^ $(LIBS) -o $@

$(BUILD)/tests/%: tests/%.c $(TEST_SUPPORT) $(LIB) $(wildcard tests/support/*.h)
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) $(CHECK_CFLAGS) -Itests/support $< $(TEST_SUPPORT) $(LIB) \
	    $(CHECK_LIBS) $(LIBS) -o $@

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
	    CK_FORK=no valgrind -q --leak-check=full --errors-for-leak-kinds=definite,indirect \
	        --error-exitcode=9 $$t > $(BUILD)/tests/memcheck.log 2>&1 || \
	        { cat $(BUILD)/tests/memcheck.log; exit 1; }; \
	done

$(BUILD)/bench_load: bench/bench_load.c $(LIB)
	$(CC) $(ALL_CFLAGS) $< $(LIB) $(LIBS) -o $@

$(BUILD)/bench_gen_jobs: bench/gen_jobs.c
	$(CC) $(ALL_CFLAGS) $< -lm -o $@

$(BUILD)/bench_peak: bench/peak.c
	$(CC) $(ALL_CFLAGS) $< -o $@

# Figures on ../shared's workloads and on job scaling; see bench/run.sh
# (BENCH=jobs or BENCH=shared runs one part).
bench: deps
	@$(MAKE) --no-print-directory all $(BUILD)/bench_load $(BUILD)/bench_gen_jobs $(BUILD)/bench_peak
	@BUILD=$(BUILD) sh bench/run.sh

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
	rm -rf build build-san out
