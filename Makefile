# anamica - terminal viewer and measuring tool for 3-D medical scans.
#   make            build build/anamica
#   make run        install missing Debian packages, build, start on the sample
#   make check      install the missing Debian packages the tests use, build,
#                   and run every test (last line: "N passed, N failed")
#   make sanitize   the tests under AddressSanitizer + UndefinedBehaviorSanitizer
#   make bench      benchmarks against peers (never part of check)
#   make install PREFIX=/usr/local
# Switches (checked): WERROR=0|1  (CI sets 1)

CC      ?= cc
PREFIX  ?= /usr/local
WERROR  ?= 0
BUILD   ?= build
SAN     ?= 0

ifeq ($(filter $(WERROR),0 1),)
$(error WERROR must be 0 or 1, not '$(WERROR)')
endif
ifeq ($(filter $(SAN),0 1),)
$(error SAN must be 0 or 1, not '$(SAN)')
endif

PKGS     = ncursesw libsixel libpng zlib
# Lazy (=) so that `make run` can install pkg-config and the -dev packages first.
PKG_CFLAGS = $(shell pkg-config --cflags $(PKGS) 2>/dev/null)
PKG_LIBS   = $(shell pkg-config --libs $(PKGS) 2>/dev/null)

WARN    = -Wall -Wextra -Wpedantic -Wshadow -Wstrict-prototypes -Wmissing-prototypes \
          -Wwrite-strings -Wno-unused-parameter
ifeq ($(WERROR),1)
WARN   += -Werror
endif
OPT     = -O2 -g
ifeq ($(SAN),1)
OPT     = -O1 -g -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
endif
CPPFLAGS += -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE
CFLAGS  += -std=c11 $(OPT) $(WARN) -pthread
LDLIBS  += $(PKG_LIBS) -lm -pthread

LIB_SRC  = $(sort $(wildcard src/core/*.c src/io/*.c src/alg/*.c src/show/*.c src/job/*.c src/script/*.c src/ops/*.c))
CLI_SRC  = $(sort $(wildcard src/cli/*.c))
UI_SRC   = $(sort $(wildcard src/ui/*.c))
TEST_SRC = $(sort $(wildcard tests/*.c))
TEST_GROUPS = $(patsubst tests/t_%.c,%,$(filter tests/t_%.c,$(TEST_SRC)))

LIB_OBJ  = $(LIB_SRC:%.c=$(BUILD)/%.o)
CLI_OBJ  = $(CLI_SRC:%.c=$(BUILD)/%.o) $(UI_SRC:%.c=$(BUILD)/%.o)
# The command line and the viewer without main(): the unit tests reach them.
APP_OBJ  = $(filter-out $(BUILD)/src/cli/main.o,$(CLI_OBJ))
TEST_OBJ = $(TEST_SRC:%.c=$(BUILD)/%.o)

BIN  = $(BUILD)/anamica
TBIN = $(BUILD)/tests/run
LIBA = $(BUILD)/libanamica.a
APPA = $(BUILD)/libanamica_app.a

.PHONY: FORCE man all run check sanitize bench install clean deps deps-test check-deps lint tests
all: $(BIN)

$(BUILD)/%.o: %.c
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) $(CFLAGS) $(PKG_CFLAGS) -MMD -MP -c $< -o $@

$(LIBA): $(LIB_OBJ)
	@rm -f $@
	$(AR) rcs $@ $^

$(APPA): $(APP_OBJ)
	@rm -f $@
	$(AR) rcs $@ $^

$(BIN): $(CLI_OBJ) $(LIBA)
	$(CC) $(CFLAGS) -o $@ $(CLI_OBJ) $(LIBA) $(LDFLAGS) $(LDLIBS)

# The test list comes from the file names, so adding tests/t_x.c is enough.
$(BUILD)/tests/groups.inc: $(TEST_SRC) Makefile
	@mkdir -p $(dir $@)
	@printf '%s\n' $(foreach g,$(TEST_GROUPS),'T_GROUP($(g))') > $@.tmp && mv $@.tmp $@

# The command handlers come from the CLI_COMMAND(name) lines.
# Both lists are made on every run and replaced only when they change, so a
# deleted source leaves no stale entry behind.
$(BUILD)/cli/cli_cmds.inc: FORCE
	@mkdir -p $(dir $@)
	@sed -n 's/^CLI_COMMAND(\([a-z_0-9]*\))$$/CLI_CMD(\1)/p' \
	    $(filter src/cli/cmd_%.c,$(CLI_SRC)) > $@.tmp
	@cmp -s $@.tmp $@ && rm -f $@.tmp || mv $@.tmp $@

# The operation registry comes from the OP_DECLARE(name) (and OP_ACTION) lines
# of src/ops/op_*.c.
OPS_SRC = $(sort $(wildcard src/ops/op_*.c))
$(BUILD)/ops/ops.inc: FORCE
	@mkdir -p $(dir $@)
	@sed -n 's/^OP_\(DECLARE\|ACTION\|ACTION_F\)(\([a-z_0-9]*\)[,)].*$$/OP_ENTRY(\2)/p' \
	    $(OPS_SRC) > $@.tmp
	@cmp -s $@.tmp $@ && rm -f $@.tmp || mv $@.tmp $@

$(BUILD)/src/ops/op_table.o: $(BUILD)/ops/ops.inc
$(BUILD)/src/ops/op_table.o: CPPFLAGS += -I$(BUILD)/ops

$(BUILD)/src/cli/main.o: $(BUILD)/cli/cli_cmds.inc
$(BUILD)/src/cli/main.o: CPPFLAGS += -I$(BUILD)/cli
$(BUILD)/src/ui/ui_main.o: CPPFLAGS += -DANAMICA_KEYMAPS_DIR='"$(PREFIX)/share/anamica/keymaps"'

$(BUILD)/tests/main.o: $(BUILD)/tests/groups.inc
$(BUILD)/tests/%.o: CPPFLAGS += -I$(BUILD)/tests -Isrc

$(TBIN): $(TEST_OBJ) $(APPA) $(LIBA)
	$(CC) $(CFLAGS) -o $@ $(TEST_OBJ) $(APPA) $(LIBA) $(LDFLAGS) $(LDLIBS)

tests: $(BIN) $(TBIN)

# Like `make run`: the packages first (.ci/deps test), then the build, so that
# the lazy PKG_CFLAGS see the -dev packages it may have installed.
check: deps-test
	@$(MAKE) --no-print-directory tests
	@sh tests/check.sh $(BUILD)

sanitize:
	$(MAKE) BUILD=build-san SAN=1 check

# Each tests/bench/bench_NAME.c is a benchmark driver (build/bench_NAME);
# each tests/bench/run_NAME.sh runs one against its peers (see tests/bench.sh).
BENCH_BIN = $(patsubst tests/bench/%.c,$(BUILD)/%,$(wildcard tests/bench/bench_*.c))
$(BUILD)/bench_%: tests/bench/bench_%.c $(LIBA)
	$(CC) $(CPPFLAGS) -Isrc $(CFLAGS) $(PKG_CFLAGS) -o $@ $< $(LIBA) $(LDFLAGS) $(LDLIBS)

bench: $(BIN) $(BENCH_BIN)
	@sh tests/bench.sh $(BUILD)

deps:
	@sh .ci/deps build

deps-test:
	@sh .ci/deps test

run: deps
	@$(MAKE) --no-print-directory all
	@sh tests/demo.sh $(BUILD)

install: $(BIN)
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/share/anamica/keymaps \
	           $(DESTDIR)$(PREFIX)/share/man/man1
	install -m 755 $(BIN) $(DESTDIR)$(PREFIX)/bin/anamica
	install -m 644 keymaps/* $(DESTDIR)$(PREFIX)/share/anamica/keymaps/
	install -m 644 doc/anamica.1 $(DESTDIR)$(PREFIX)/share/man/man1/anamica.1

# Only src/ui may include curses; the core never prints.
check-deps:
	@! grep -rlE '#include *[<"](n?curses|ncursesw/)' src --include=*.c --include=*.h \
	    | grep -v '^src/ui/' || (echo "curses included outside src/ui" && false)
	@! grep -rnE '\b(printf|fprintf|puts|perror)\s*\(' src/core src/io src/alg \
	    || (echo "the core must not print" && false)
	@echo "check-deps: ok"

# Lines over 100 characters (printed as file:line): the C under src/ and tests/,
# the test and CI scripts.  /dev/null: grep never reads stdin, -H names each file.
LINT_SCRIPTS = $(wildcard tests/*.sh tests/*/*.sh tests/*/*.py .ci/*) doc/man.py
lint: check-deps
	@! grep -rnP '\t' src tests --include=*.c --include=*.h || (echo "tabs found" && false)
	@! grep -rnE ' +$$' src tests --include=*.c --include=*.h || (echo "trailing space" && false)
	@! { LC_ALL=C.UTF-8 grep -rnE '^.{101}' src tests --include=*.c --include=*.h; \
	     LC_ALL=C.UTF-8 grep -HnE '^.{101}' /dev/null $(LINT_SCRIPTS); } | cut -d: -f1,2 | grep . \
	    || (echo "lines over 100 characters" && false)
	@echo "lint: ok"

# The man page's command sections from the table (tests/cli_man.sh checks them).
man: $(BIN)
	@python3 doc/man.py $(BIN) doc/anamica.1

clean:
	rm -rf build build-san

-include $(shell find $(BUILD) -name '*.d' 2>/dev/null)

# libFuzzer targets (clang): make fuzz FUZZ_SECONDS=N runs each for N seconds
FUZZ_SECONDS ?= 60
fuzz:
	@sh tests/fuzz/run.sh $(FUZZ_SECONDS)

# make charts: speed-against-error charts into doc/charts/ (doc/accuracy.md)
$(BUILD)/charts_run: tests/charts/charts.c $(LIBA)
	$(CC) $(CPPFLAGS) -Isrc $(CFLAGS) $(PKG_CFLAGS) -o $@ $< $(LIBA) $(LDFLAGS) $(LDLIBS)
.PHONY: charts
charts: $(BUILD)/charts_run
	@sh tests/charts/run.sh $(BUILD)
