scene: carry
T: ten
