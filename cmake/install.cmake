# install rules added later
