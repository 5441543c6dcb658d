# make gallery — the failure gallery: every scene in models/stress/ rendered
# with every shading method onto one labelled contact sheet, $(OUT)/gallery.png
# ($(OUT)/gallery.ppm when built without libpng); and the texturing figure,
# $(OUT)/textures.png: perspective-correct against affine, and the mip levels.  The tool is
# src/tools/gallery.c with its bitmap font src/tools/font5x9.c; it is not part
# of libscanlit.  GALLERY_THUMB sets the thumbnail width in pixels.
GALLERY        := $(BUILD)/tools/gallery
GALLERY_SCENES := $(sort $(wildcard models/stress/*.scene))
GALLERY_OUT    := $(OUT)/gallery.$(if $(PNG_LIBS),png,ppm)
GALLERY_THUMB  ?= 96

.PHONY: gallery
gallery: $(GALLERY)
	@mkdir -p $(OUT)
	$(GALLERY) --thumb $(GALLERY_THUMB) -o $(GALLERY_OUT) $(GALLERY_SCENES)
	$(GALLERY) --textures --thumb $(GALLERY_THUMB) -o $(OUT)/textures.$(if $(PNG_LIBS),png,ppm)

$(GALLERY): src/tools/gallery.c src/tools/font5x9.c src/tools/font5x9.h $(LIB)
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CFLAGS) -Isrc/tools -o $@ src/tools/gallery.c src/tools/font5x9.c $(LIB) $(SAN_LDFLAGS) $(LIBS)

# test_gallery compiles the font source in (tests/test_gallery.c).
$(BUILD)/tests/test_gallery: src/tools/font5x9.c
