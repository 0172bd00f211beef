"""FE contact stage: elastic gear sectors, frictional contact, mesh stiffness, gauge strains."""
