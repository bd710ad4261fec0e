build-iso/tests/t_fuzzreg.o: tests/t_fuzzreg.c src/core/err.h \
 src/core/vol.h src/core/err.h src/core/mat.h src/io/vio.h \
 src/io/../core/err.h src/io/../core/img.h src/io/../core/err.h \
 src/io/../core/vol.h src/io/raw.h tests/t.h
src/core/err.h:
src/core/vol.h:
src/core/err.h:
src/core/mat.h:
src/io/vio.h:
src/io/../core/err.h:
src/io/../core/img.h:
src/io/../core/err.h:
src/io/../core/vol.h:
src/io/raw.h:
tests/t.h:
