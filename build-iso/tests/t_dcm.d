build-iso/tests/t_dcm.o: tests/t_dcm.c src/core/err.h src/core/vol.h \
 src/core/err.h src/core/mat.h src/io/dcm.h src/io/../core/err.h \
 src/io/../core/vol.h tests/t.h
src/core/err.h:
src/core/vol.h:
src/core/err.h:
src/core/mat.h:
src/io/dcm.h:
src/io/../core/err.h:
src/io/../core/vol.h:
tests/t.h:
