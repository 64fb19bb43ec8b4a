"""Words from audio: pocketsphinx (:mod:`.stt`) or the optional Whisper (:mod:`.whisper`) behind
one :class:`.stt.Recognizer` interface, what pocketsphinx may hear, generated from the domain
file (:mod:`.vocab`), and the wake word (:mod:`.wake`)."""
