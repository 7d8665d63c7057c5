# ---- install ------------------------------------------------------------------------------------
# tvg.pc is written at every install: it depends on PREFIX, LIBDIR and INCLUDEDIR of this call.
.PHONY: install uninstall

install: all ## header, both libraries and tvg.pc into $DESTDIR$PREFIX (PREFIX=/usr/local DESTDIR=)
	@mkdir -p $(B)
	sed -e 's|@PREFIX@|$(PREFIX)|' -e 's|@LIBDIR@|$(patsubst $(PREFIX)%,$${prefix}%,$(LIBDIR))|' \
	  -e 's|@INCLUDEDIR@|$(patsubst $(PREFIX)%,$${prefix}%,$(INCLUDEDIR))|' \
	  -e 's|@VERSION@|$(VERSION)|' tvg.pc.in > $(B)/tvg.pc
	install -d $(DESTDIR)$(INCLUDEDIR) $(DESTDIR)$(LIBDIR) $(DESTDIR)$(PKGCONFIGDIR)
	install -m 644 include/tvg.h $(DESTDIR)$(INCLUDEDIR)/tvg.h
	install -m 644 $(STATIC) $(DESTDIR)$(LIBDIR)/libtvg.a
	install -m 755 $(SHARED) $(DESTDIR)$(LIBDIR)/libtvg.so.$(VERSION)
	ln -sf libtvg.so.$(VERSION) $(DESTDIR)$(LIBDIR)/libtvg.so.$(MAJOR)
	ln -sf libtvg.so.$(MAJOR) $(DESTDIR)$(LIBDIR)/libtvg.so
	install -m 644 $(B)/tvg.pc $(DESTDIR)$(PKGCONFIGDIR)/tvg.pc

uninstall: ## remove what make install installed (same PREFIX and DESTDIR)
	rm -f $(DESTDIR)$(INCLUDEDIR)/tvg.h $(DESTDIR)$(LIBDIR)/libtvg.a \
	  $(DESTDIR)$(LIBDIR)/libtvg.so.$(VERSION) $(DESTDIR)$(LIBDIR)/libtvg.so.$(MAJOR) \
	  $(DESTDIR)$(LIBDIR)/libtvg.so $(DESTDIR)$(PKGCONFIGDIR)/tvg.pc
