"""Files: atomic writes (:mod:`.atomic`), pixel limits of untrusted images
(:mod:`.limits`), image reading and encoding (:mod:`.images`), the stored PNG
(:mod:`.pngstore`), the mask PNG (:mod:`.maskpng`), the EXR writer (:mod:`.exr`), text files
(:mod:`.textfiles`)."""
