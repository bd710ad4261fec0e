build-iso/src/alg/shade.o: src/alg/shade.c src/alg/shade.h
src/alg/shade.h:
