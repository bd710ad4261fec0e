build-iso/src/core/mat.o: src/core/mat.c src/core/mat.h
src/core/mat.h:
