# ---- install ------------------------------------------------------------------------------------
# tvg.pc and the CMake package files are written at every install: they depend on PREFIX, LIBDIR
# and INCLUDEDIR of this call.
.PHONY: install uninstall cmake-check

# CMake package files (cmake/*.cmake.in) in LIBDIR/cmake/tvg. Relocatable when LIBDIR and
# INCLUDEDIR lie under PREFIX (the usual case): the paths are then relative to the config file's
# own directory (CONFIG_TO_PREFIX leads from LIBDIR/cmake/tvg back to PREFIX); otherwise absolute.
CMAKEDIR = $(LIBDIR)/cmake/tvg
cm_empty :=
cm_space := $(cm_empty) $(cm_empty)
cm_rel = $(patsubst $(PREFIX)/%,%,$(1))
cm_under = $(filter-out $(1),$(call cm_rel,$(1)))
CONFIG_TO_PREFIX = $(subst $(cm_space),/,$(foreach d,$(subst /, ,$(call cm_rel,$(LIBDIR))),..))/../..
cm_path = $(if $(and $(call cm_under,$(LIBDIR)),$(call cm_under,$(1))),$${_tvg_prefix}/$(call cm_rel,$(1)),$(1))
CMAKE_STATIC_LIBS = $(subst $(cm_space),;,$(patsubst -l%,%,$(filter -l%,$(LAPACK_LIBS))))
SIZEOF_VOID_P := $(shell echo __SIZEOF_POINTER__ | $(CC) -E -P - 2>/dev/null | tail -1)
CMAKE_SUBST = -e 's|@CONFIG_TO_PREFIX@|$(CONFIG_TO_PREFIX)|' -e 's|@VERSION@|$(VERSION)|g' \
  -e 's|@MAJOR@|$(MAJOR)|g' -e 's|@STATIC_LIBS@|$(CMAKE_STATIC_LIBS)|' \
  -e 's|@SIZEOF_VOID_P@|$(SIZEOF_VOID_P)|g' \
  -e 's|"$${_tvg_prefix}/@LIBDIR_REL@"|"$(call cm_path,$(LIBDIR))"|' \
  -e 's|"$${_tvg_prefix}/@INCLUDEDIR_REL@"|"$(call cm_path,$(INCLUDEDIR))"|'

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
	sed $(CMAKE_SUBST) cmake/tvgConfig.cmake.in > $(B)/tvgConfig.cmake
	sed $(CMAKE_SUBST) cmake/tvgConfigVersion.cmake.in > $(B)/tvgConfigVersion.cmake
	install -d $(DESTDIR)$(CMAKEDIR)
	install -m 644 $(B)/tvgConfig.cmake $(B)/tvgConfigVersion.cmake $(DESTDIR)$(CMAKEDIR)

uninstall: ## remove what make install installed (same PREFIX and DESTDIR)
	rm -f $(DESTDIR)$(INCLUDEDIR)/tvg.h $(DESTDIR)$(LIBDIR)/libtvg.a \
	  $(DESTDIR)$(LIBDIR)/libtvg.so.$(VERSION) $(DESTDIR)$(LIBDIR)/libtvg.so.$(MAJOR) \
	  $(DESTDIR)$(LIBDIR)/libtvg.so $(DESTDIR)$(PKGCONFIGDIR)/tvg.pc \
	  $(DESTDIR)$(CMAKEDIR)/tvgConfig.cmake $(DESTDIR)$(CMAKEDIR)/tvgConfigVersion.cmake
	-rmdir $(DESTDIR)$(CMAKEDIR) 2>/dev/null

# A CMake project (tests/cmake) builds the README's C example against a staged install, with
# tvg::tvg and with tvg::tvg_static, after the staged tree has been moved elsewhere: the package
# files must be relocatable (no absolute path of PREFIX or the stage in them).
CMAKE_STAGE := $(abspath $(B)/cmake-stage)
CMAKE_MOVED := $(abspath $(B)/cmake-moved)
cmake-check: all ## a CMake consumer: find_package(tvg) from a staged, then moved, install; tvg::tvg and tvg::tvg_static
	rm -rf $(CMAKE_STAGE) $(CMAKE_MOVED) $(B)/cmake-consumer
	$(MAKE) install DESTDIR=$(CMAKE_STAGE) PREFIX=/usr/local
	mkdir -p $(CMAKE_MOVED) && mv $(CMAKE_STAGE)/usr/local $(CMAKE_MOVED)/prefix
	! grep -n '/usr/local\|$(CMAKE_STAGE)' $(CMAKE_MOVED)/prefix/lib/cmake/tvg/*.cmake
	cmake -S tests/cmake -B $(B)/cmake-consumer -DCMAKE_PREFIX_PATH=$(CMAKE_MOVED)/prefix \
	  -DTVG_EXPECT_VERSION=$(VERSION) -DTVG_EXAMPLE=$(abspath examples/readme.c) > $(B)/cmake-consumer.log \
	  || { cat $(B)/cmake-consumer.log; exit 1; }
	cmake --build $(B)/cmake-consumer >> $(B)/cmake-consumer.log || { cat $(B)/cmake-consumer.log; exit 1; }
	$(RUN) $(B)/cmake-consumer/readme_shared
	$(RUN) $(B)/cmake-consumer/readme_static
	readelf -d $(B)/cmake-consumer/readme_shared | grep -q 'NEEDED.*libtvg.so.$(MAJOR)'
	! readelf -d $(B)/cmake-consumer/readme_static | grep -q 'NEEDED.*libtvg'
	@echo "cmake-check: find_package(tvg $(VERSION)) from a moved install, tvg::tvg and tvg::tvg_static ok"
