# make install PREFIX=DIR [DESTDIR=STAGE]: the release tools in PREFIX/bin, a man page per
# tool generated from its --help and --version by help2man (Debian package help2man, an
# optional dependency of this target only: without it the man pages are left out, with a
# note) in PREFIX/share/man/man1, and a bash completion per tool generated from the
# options its --help lists, in PREFIX/share/bash-completion/completions.
# make install-check (part of make test): installs into a temporary prefix and checks it.

PREFIX ?= /usr/local
ifneq ($(words $(PREFIX) x$(DESTDIR)),2)
$(error PREFIX and DESTDIR must not contain whitespace)
endif
define newline


endef
TOOL_NAMES := $(TOOL_SRC:tools/%.cpp=%)
MAN_PAGES := $(TOOL_NAMES:%=$(B)/man/%.1)
COMPLETIONS := $(TOOL_NAMES:%=$(B)/completion/%)
HELP2MAN := $(shell command -v help2man 2>/dev/null)

.PHONY: install install-check man completions
man: $(MAN_PAGES)
completions: $(COMPLETIONS)

# The NAME line is the tool's first source comment ("// gran-cg: coarse-grain ...").
$(B)/man/%.1: $(BIN)/% tools/%.cpp
	@mkdir -p $(@D)
	help2man --no-info --no-discard-stderr --version-string='$(VERSION)' \
	    --name="$$(sed -n '1s|^// [^:]*: *||p' tools/$*.cpp)" --output=$@.tmp $(BIN)/$* && mv -f $@.tmp $@

# Every long option --help lists, offered after the tool's name; files complete as usual.
$(B)/completion/%: $(BIN)/%
	@mkdir -p $(@D)
	opts=$$($(BIN)/$* --help | grep -oE -- '--[a-z][a-z0-9-]*' | LC_ALL=C sort -u | tr '\n' ' '); \
	printf '# bash completion for %s, generated from its --help\ncomplete -o default -W "%s" %s\n' \
	    '$*' "$${opts% }" '$*' > $@.tmp && mv -f $@.tmp $@

# $(call install_into,PREFIX-WITH-DESTDIR): the commands of make install.
define install_into
install -d "$(1)/bin" "$(1)/share/bash-completion/completions"
install -m 755 $(TOOLS) "$(1)/bin/"
install -m 644 $(COMPLETIONS) "$(1)/share/bash-completion/completions/"
$(if $(HELP2MAN),install -d "$(1)/share/man/man1" && install -m 644 $(MAN_PAGES) "$(1)/share/man/man1/",echo "install: help2man not found (apt-get install help2man): no man pages" >&2)
endef

install: tools $(COMPLETIONS) $(if $(HELP2MAN),$(MAN_PAGES))
	$(call install_into,$(DESTDIR)$(PREFIX))

# Into a fresh prefix: every tool runs from there, each completion names the tool's
# options, each man page (when help2man is installed) renders with its options.
install-check: tools $(COMPLETIONS) $(if $(HELP2MAN),$(MAN_PAGES))
	tmp=$$(mktemp -d) && trap 'rm -rf "$$tmp"' EXIT && \
	{ $(subst $(newline), && ,$(call install_into,$$tmp/prefix)); } && \
	bash tests/install_check.sh "$$tmp/prefix" $(TOOL_NAMES)
test: install-check
