"""The speech module of RoSA (paper 5.7) as a plugin: wake word, VAD, STT, NLU and TTS, offline.

One subpackage per stage, so that each can be read, tested and swapped on its own:

- :mod:`.listening`: the audio front end -- microphone and WAV in, noise suppression, voice
  activity, and when a command is over;
- :mod:`.recognition`: words from audio -- pocketsphinx or Whisper, the vocabulary generated
  from the domain file, the wake word;
- :mod:`.adaptation`: the recogniser fitted to one person's voice, and where it is kept;
- :mod:`.understanding`: intents and CubeAction entities from the words, and how sure they are.

The domain file (:mod:`.domain`) feeds all of them: the recogniser's vocabulary, the
enrolment's prompts and the understanding's training sentences.  :mod:`.pipeline` joins the
stages, :mod:`.plugin` offers them to a workstation, :mod:`.tts` speaks, and
:mod:`.testaudio` synthesises test speech for the tests and the benchmark.
"""
