build-iso/tests/t_view.o: tests/t_view.c src/alg/view.h \
 src/alg/../core/err.h tests/t.h
src/alg/view.h:
src/alg/../core/err.h:
tests/t.h:
