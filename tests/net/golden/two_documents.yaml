format: 1
places: []
---
format: 1
