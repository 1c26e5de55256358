"""Files: atomic writes (:mod:`.atomic`), pixel limits of untrusted images
(:mod:`.limits`), image reading and encoding (:mod:`.images`), the stored PNG
(:mod:`.pngstore`), the run-deflated mask PNG (:mod:`.pngruns`), the EXR writer (:mod:`.exr`)."""
