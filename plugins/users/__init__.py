"""The user store of RoSA (paper 5.1.4): who a person is, shared by every workstation.

Each person has an id, a name, a preferred hand, face embeddings (front, left and right
views, recorded at registration on WS2, paper 5.8.2), a session status, the last state of a
workstation to restore when they come back, and their progress through the tutorial and the
survey.  The data lives in one SQLite file (:mod:`.store`) that WS1 and WS2 open at once;
:mod:`.plugin` offers it to behaviours and :mod:`.cli` to the operator
(``rosa-engine users list | show NAME | forget NAME``).
"""

from .errors import UserStoreError
from .records import Forgotten, Progress, User
from .store import UserStore

__all__ = ["Forgotten", "Progress", "User", "UserStore", "UserStoreError"]
