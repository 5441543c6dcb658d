# mk/install.mk — the library as users link it.
#   make shared      $(BUILD)/libscanlit.so.MAJOR.MINOR (soname libscanlit.so.MAJOR)
#   make install     [PREFIX=/usr/local] [DESTDIR=]: the CLI, libscanlit.a,
#                    the shared library and its two links, the headers under
#                    include/scanlit/, scanlit.pc and the scanlit(1) man page
#   make uninstall   removes exactly those files (and include/scanlit/ when
#                    it is left empty), with the same PREFIX and DESTDIR
#
# The shared library is built from objects of its own, compiled with
# -fPIC into $(BUILD)/pic/: libscanlit.a and the CLI are compiled as
# without it.  It exports the sl_ symbols only (mk/libscanlit.map) and is
# linked against its dependencies, so `-lscanlit` is all a program needs;
# a static link takes scanlit.pc's Libs.private too (pkg-config --static).
# MAJOR.MINOR are the first two numbers of SL_VERSION (scanlit.h).

SL_VERSION_STR := $(shell sed -n 's/^\#define SL_VERSION "\(.*\)"/\1/p' include/scanlit/scanlit.h)
SO_MAJOR   := $(word 1,$(subst ., ,$(SL_VERSION_STR)))
SO_MINOR   := $(word 2,$(subst ., ,$(SL_VERSION_STR)))
SO_NAME    := libscanlit.so.$(SO_MAJOR)
SO_FILE    := libscanlit.so.$(SO_MAJOR).$(SO_MINOR)
SHARED     := $(BUILD)/$(SO_FILE)
PIC_OBJ    := $(LIB_SRC:%.c=$(BUILD)/pic/%.o)
INST_HDRS  := $(notdir $(wildcard include/scanlit/*.h))
MANDIR     ?= $(PREFIX)/share/man
D          := $(DESTDIR)$(PREFIX)

.PHONY: shared install uninstall

shared: $(SHARED)

$(BUILD)/pic/src/core/%.o: src/core/%.c $(HEADERS) $(BUILD)/flags
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) $(CORE_CFLAGS) -fPIC -Isrc/core -c $< -o $@

$(BUILD)/pic/%.o: %.c $(HEADERS) $(BUILD)/flags
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -fPIC -Isrc -c $< -o $@

$(SHARED): $(PIC_OBJ) mk/libscanlit.map $(BUILD)/flags
	$(CC) -shared $(SAN_LDFLAGS) -Wl,-soname,$(SO_NAME) -Wl,--version-script,mk/libscanlit.map \
	    -o $@ $(PIC_OBJ) $(LIBS)

install: all $(SHARED)
	install -d $(D)/bin $(D)/lib/pkgconfig $(D)/include/scanlit $(DESTDIR)$(MANDIR)/man1
	install -m 755 $(CLI) $(D)/bin/scanlit
	install -m 644 $(LIB) $(D)/lib/libscanlit.a
	install -m 755 $(SHARED) $(D)/lib/$(SO_FILE)
	ln -sf $(SO_FILE) $(D)/lib/$(SO_NAME)
	ln -sf $(SO_NAME) $(D)/lib/libscanlit.so
	install -m 644 include/scanlit/*.h $(D)/include/scanlit/
	sed -e 's|@PREFIX@|$(PREFIX)|' -e 's|@VERSION@|$(SL_VERSION_STR)|' \
	    -e 's|@LIBS@|$(strip $(LIBS))|' scanlit.pc.in > $(D)/lib/pkgconfig/scanlit.pc
	install -m 644 man/scanlit.1 $(DESTDIR)$(MANDIR)/man1/scanlit.1

uninstall:
	rm -f $(D)/bin/scanlit $(D)/lib/libscanlit.a $(D)/lib/$(SO_FILE) $(D)/lib/$(SO_NAME) \
	    $(D)/lib/libscanlit.so $(D)/lib/pkgconfig/scanlit.pc $(DESTDIR)$(MANDIR)/man1/scanlit.1
	rm -f $(addprefix $(D)/include/scanlit/,$(INST_HDRS))
	-rmdir $(D)/include/scanlit 2>/dev/null
