"""The speech module of RoSA (paper 5.7) as a plugin: wake word, VAD, STT, NLU and TTS, offline.

Small modules, one per stage: :mod:`.audio` (microphone and WAV in), :mod:`.vad`, :mod:`.wake`,
:mod:`.stt`, :mod:`.nlu`, :mod:`.tts`, joined by :mod:`.pipeline` and offered to a workstation
by :mod:`.plugin`.  One domain file (:mod:`.domain`) generates the recogniser's vocabulary
(:mod:`.vocab`) and the NLU's training sentences.
"""
