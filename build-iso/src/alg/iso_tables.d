build-iso/src/alg/iso_tables.o: src/alg/iso_tables.c src/alg/iso_tables.h
src/alg/iso_tables.h:
