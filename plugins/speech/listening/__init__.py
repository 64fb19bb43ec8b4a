"""The audio front end: frames in (:mod:`.audio`), stationary noise out (:mod:`.denoise`),
voice activity and segments (:mod:`.vad`), and the end-of-command policy (:mod:`.endpoint`).

Everything here works on 30 ms frames stamped with the workstation clock, so the same audio
gives the same segments on a simulated clock."""
