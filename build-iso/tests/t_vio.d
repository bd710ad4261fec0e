build-iso/tests/t_vio.o: tests/t_vio.c src/core/alloc.h src/core/err.h \
 src/core/orient.h src/core/mat.h src/io/rfile.h src/io/../core/err.h \
 src/io/vio.h src/io/../core/img.h src/io/../core/err.h \
 src/io/../core/vol.h src/io/../core/mat.h src/io/raw.h tests/t.h
src/core/alloc.h:
src/core/err.h:
src/core/orient.h:
src/core/mat.h:
src/io/rfile.h:
src/io/../core/err.h:
src/io/vio.h:
src/io/../core/img.h:
src/io/../core/err.h:
src/io/../core/vol.h:
src/io/../core/mat.h:
src/io/raw.h:
tests/t.h:
