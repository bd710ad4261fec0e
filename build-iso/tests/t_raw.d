build-iso/tests/t_raw.o: tests/t_raw.c src/core/err.h src/core/vol.h \
 src/core/err.h src/core/mat.h src/io/raw.h src/io/../core/err.h \
 src/io/../core/vol.h tests/t.h
src/core/err.h:
src/core/vol.h:
src/core/err.h:
src/core/mat.h:
src/io/raw.h:
src/io/../core/err.h:
src/io/../core/vol.h:
tests/t.h:
