# Words after which a typed lower-case letter that is also a word of the domain ("a", "i") is
# a cube's letter (plugins/speech/understanding/understand.py): "give me the a" names the A,
# "give me a black cube" names none.  The colours of the domain file count as such words
# too; a letter that is no word of the domain ("e") needs only a word the templates put
# before a letter.
before_letter: [the, letter]
