build-iso/tests/t_mha.o: tests/t_mha.c src/core/alloc.h src/core/err.h \
 src/core/err.h src/core/vol.h src/core/mat.h src/io/mha.h \
 src/io/../core/err.h src/io/../core/vol.h tests/t.h
src/core/alloc.h:
src/core/err.h:
src/core/err.h:
src/core/vol.h:
src/core/mat.h:
src/io/mha.h:
src/io/../core/err.h:
src/io/../core/vol.h:
tests/t.h:
