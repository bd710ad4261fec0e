build-iso/src/io/dcmparse.o: src/io/dcmparse.c src/io/dcmparse.h \
 src/io/../core/err.h
src/io/dcmparse.h:
src/io/../core/err.h:
