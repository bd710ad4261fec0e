build-iso/src/core/orient.o: src/core/orient.c src/core/orient.h \
 src/core/mat.h
src/core/orient.h:
src/core/mat.h:
