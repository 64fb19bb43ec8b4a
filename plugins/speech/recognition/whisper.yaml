# What Whisper (stt.engine: whisper, plugins/speech/recognition/whisper.py) is told, and how its words
# are mapped to the domain's.  Chosen on the speech benchmark's dev split only.
#
# prompt: the initial_prompt, the domain's vocabulary; {letters} is the table's letters.
prompt: >-
  Hey Rosa. Give me, hand me, pick up, put, place, move, take, stack, next to, on top of,
  over there, here, this one, stop, yes, no. The black cube, the white cube, letters {letters}.
# after: words after which a letter's name is read as the letter (the colours are added).
after: [the, letter]
# letters: spellings Whisper writes for a letter's name, beside the domain file's own.
letters:
  C: [sea, seat, see]
  B: [bead, bee]
  O: [hole]
  S: [ass, has, es]
# phrases: word sequences Whisper writes for the domain's.
phrases:
  hey rose: hey rosa
