# make compare-example: scanlit against OpenGL on the canonical scene, Gouraud,
# the printed figures and the difference heat map in out/compare-diff.png.
.PHONY: compare-example
compare-example: all
	@mkdir -p $(OUT)
	$(CLI) compare models/sphere.scene --shading gouraud --specular halfway --viewer infinite \
	    --diff $(OUT)/compare-diff.png --max-mismatch 0.01 --min-within1 99.9 --max-diff 2
