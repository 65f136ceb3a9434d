# Two turntables, rendered by make: `make -j4` renders every frame, and
# after a change only the frames whose inputs changed. scanlit --list
# names the frames and scanlit -M what each is made from (the scene, its
# mesh files and textures); one pattern rule per job renders one frame
# by its number.
#
#     make -j4                 # every frame
#     touch tetra.obj; make    # tetra's frames again, not ring's
SCANLIT ?= scanlit
SCENES   = tetra.json ring.json
FRAMES  := $(shell $(SCANLIT) --list $(SCENES))

all: $(FRAMES)

tetra/f-%.png:
	$(SCANLIT) -q -j1 -f $* tetra.json

ring/f-%.png:
	$(SCANLIT) -q -j1 -f $* ring.json

deps.mk: $(SCENES)
	$(SCANLIT) -M $(SCENES) > $@

ifneq ($(MAKECMDGOALS),clean)
include deps.mk
endif

clean:
	rm -rf tetra ring deps.mk

.PHONY: all clean
