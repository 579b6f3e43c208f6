# assets: the bundled demo characters and the kits; the generator that makes the characters.
