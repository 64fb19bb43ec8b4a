scenario: speech — the wake word, then a spoken command, heard from WAV files
description: >
  The user says "hey rosa", pauses, and says "move the black S over there" (espeak-ng
  recordings in tests/fixtures/speech). The speech plugin hears the wake word, shows the words
  while they are spoken, and publishes the intent with the paper's CubeAction entities, the
  destination being where the user points. Run it with a workstation whose speech plugin has
  `wav_dir` set to that folder, e.g. tests/fixtures/speech/ws_speech.yaml.
duration: 7s
steps:
  - {at: 0.5s, topic: audio_file, message: {path: hey_rosa.wav}}
  - {at: 2.5s, topic: audio_file, message: {path: move_the_black_s_over_there.wav}}
expect:
  - {at: 2.4s, published: {topic: wake_word, match: {text: hey rosa}}}
  - published: {topic: utterance, match: {final: false}}
  - published: {topic: utterance, match: {text: move the black S over there, final: true}}
  - published:
      topic: intent
      match:
        name: pick_place_to_spot
        entities: {source: {letter: S, color: black}, destination: {position: spot}}
  - published: {topic: wake_word, count: 1}
