format: 1
places:
	- {id: P1}
