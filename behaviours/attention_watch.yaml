tree: attention_watch
description: >
  Hysteresis for the session: a short glance away keeps it; no attentive sighting for
  'away_limit' seconds raises attention_lost.
root:
  selector:
    memory: false
    children:
      - condition: "last_attentive == null or since(last_attentive) < away_limit"
      - do:
          - raise: attention_lost
          - set: {last_attentive: null}
