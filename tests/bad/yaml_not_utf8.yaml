image: ÿþ.pgm
